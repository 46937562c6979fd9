// Internal: the library's one spatial index over a point set, a uniform grid
// of cubic cells with a fixed visiting order. It serves every search the
// decoder does: the exact nearest neighbours of the normal predictor (spec
// §9.4.1, codec/geom/normal_grid.cc), the pair search of the coefficient
// prediction (spec §10.12.1, codec/coef/coef_prediction.cc), the centers
// within sigma of an evaluation point (spec §5.5, fit/implicit/implicit.cc),
// and the fitter's matrix assembly (fit/solve/assemble.cc).
//
// Cells. The grid's origin is the points' componentwise minimum and its cell
// edge is the caller's `cell`. The cell coordinate of a value v on axis a is
// floor((v - origin[a]) / cell) in binary64, clamped to [0, dims(a) - 1]
// (NaN and negative values to 0); dims(a) is one more than the largest
// coordinate of a point, capped at kMaxCells. Rounding is monotone, so the
// coordinate is monotone in v: the points of cells [x0, x1] are exactly the
// points whose coordinate is in [x0, x1], and a query that needs every point
// within r of q scans the cells of Coord(q - r) .. Coord(q + r) per axis.
//
// Visiting order. Rank q = 0 .. size() - 1 orders the points by cell, z
// slowest and x fastest, and within a cell by ascending point index. The
// points of cells (x0 .. x1, y, z) are one run of ranks [first, last). A
// search that visits rows in ascending (z, y) therefore visits points in a
// fixed order that depends only on the points and the cell edge, which is
// what makes a sum over them reproducible (implicit.h).
//
// Dense or sparse. When dims(x) * dims(y) * dims(z) is at most the caller's
// `dense_cells`, a table of run starts (4 bytes per cell) finds a row in
// O(1); otherwise the points' cell coordinates, sorted, are searched in
// O(log N) per row (24 bytes per point), so memory never depends on the
// span of the points, only on their number. Both give the same runs.
//
// Cost: Build is O(N + cells) dense and O(N log N) sparse; memory 4 bytes
// per point plus the table or the keys. Not thread-safe to build; every
// const method may be called concurrently.
#ifndef CSRBF_FORMAT_CELL_GRID_H_
#define CSRBF_FORMAT_CELL_GRID_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf {

class CellGrid {
 public:
  // The largest number of cells along one axis (so a cell index and every
  // product of three of them stay far inside int64 and double).
  static constexpr int64_t kMaxCells = int64_t{1} << 40;

  // `cell` > 0 and finite; `points` at most 2^32 - 1. A NaN coordinate is
  // placed in cell 0 of its axis and an infinite one at an end (it only
  // costs candidates). `dense_cells` = 0 forces the sparse lookup.
  CellGrid(std::span<const Vec3> points, double cell, uint64_t dense_cells);

  // The edge to use for a search radius `reach` over points spanning
  // [lo, hi] (m points): reach grown by factors of 1.25 until the grid has at
  // most max(4 m, 4096) cells, so that the 3 x 3 x 3 cells around a point
  // hold every point within reach while the table stays O(m). A degenerate
  // set (a few points over a huge box) gets larger cells, never more of them.
  // Precondition: reach > 0, hi - lo finite.
  static double SupportCell(double reach, const Vec3& lo, const Vec3& hi, size_t m);

  const Vec3& origin() const { return origin_; }
  double cell() const { return cell_; }
  int64_t dims(int axis) const { return dims_[axis]; }
  size_t size() const { return order_.size(); }
  bool dense() const { return !start_.empty(); }

  // The clamped cell coordinate of v on `axis` (see the header comment).
  int64_t Coord(double v, int axis) const {
    // floor(t) without the call: for t > 0 truncation is floor, and floor(t)
    // is below the integer dims_ - 1 exactly when t is.
    const double t = (v - origin_[axis]) / cell_;
    if (!(t >= 1)) return 0;  // also NaN
    return t < double(dims_[axis] - 1) ? int64_t(t) : dims_[axis] - 1;
  }
  // Calls visit(c, first, last) for every occupied cell in rank order: c its
  // coordinates (int64_t[3]), [first, last) the ranks of its points.
  template <typename Visit>
  void ForEachCell(Visit&& visit) const {
    if (dense()) {
      size_t i = 0;  // the table index of cell c
      int64_t c[3];
      for (c[2] = 0; c[2] < dims_[2]; ++c[2]) {
        for (c[1] = 0; c[1] < dims_[1]; ++c[1]) {
          for (c[0] = 0; c[0] < dims_[0]; ++c[0], ++i) {
            if (start_[i] != start_[i + 1])
              visit(static_cast<const int64_t*>(c), start_[i], start_[i + 1]);
          }
        }
      }
      return;
    }
    for (size_t q = 0, e = 0; q < order_.size(); q = e) {
      for (e = q + 1;
           e < order_.size() && kx_[e] == kx_[q] && ky_[e] == ky_[q] && kz_[e] == kz_[q];) {
        ++e;
      }
      const int64_t c[3] = {kx_[q], ky_[q], kz_[q]};
      visit(c, uint32_t(q), uint32_t(e));
    }
  }
  // Calls visit(first, last, cells) for the rows of the cells at Chebyshev
  // distance r >= 0 from cell c, clipped to the grid: ranks [first, last)
  // of `cells` cells, rows in ascending (z, y). A search in growing rings
  // r = 0, 1, ... visits every cell and point at most once.
  template <typename Visit>
  void ForEachRingRow(const int64_t* c, int64_t r, Visit&& visit) const {
    const int64_t x0 = std::max<int64_t>(0, c[0] - r), x1 = std::min(dims_[0] - 1, c[0] + r);
    const int64_t y0 = std::max<int64_t>(0, c[1] - r), y1 = std::min(dims_[1] - 1, c[1] + r);
    const int64_t z0 = std::max<int64_t>(0, c[2] - r), z1 = std::min(dims_[2] - 1, c[2] + r);
    uint32_t b = 0, e = 0;
    for (int64_t z = z0; z <= z1; ++z) {
      for (int64_t y = y0; y <= y1; ++y) {
        if (z - c[2] == r || c[2] - z == r || y - c[1] == r || c[1] - y == r) {
          Row(x0, x1, y, z, &b, &e);  // a whole row of the shell
          visit(b, e, uint64_t(x1 - x0 + 1));
          continue;
        }
        if (c[0] - r >= 0) {  // its two ends
          Row(c[0] - r, c[0] - r, y, z, &b, &e);
          visit(b, e, uint64_t{1});
        }
        if (c[0] + r < dims_[0]) {
          Row(c[0] + r, c[0] + r, y, z, &b, &e);
          visit(b, e, uint64_t{1});
        }
      }
    }
  }
  // The distance from q to the nearest face of the box of cells within
  // Chebyshev distance r of cell c that has cells beyond it (+inf when the
  // box covers the grid); negative when q lies outside that face. Every
  // point in a cell beyond the box differs from q by at least this on one
  // axis, up to the rounding of the cell coordinate (callers add a margin
  // or compare with <=).
  double RingGap(const Vec3& q, const int64_t* c, int64_t r) const {
    double gap = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (c[a] - r > 0) gap = std::min(gap, q[a] - (origin_[a] + double(c[a] - r) * cell_));
      if (c[a] + r + 1 < dims_[a]) {
        gap = std::min(gap, (origin_[a] + double(c[a] + r + 1) * cell_) - q[a]);
      }
    }
    return gap;
  }
  // The nearest point to q: searches rings of cells outwards from q's cell
  // until every unvisited point lies farther than the best found, so it
  // visits each cell and point at most once. dist2(rank) gives the squared
  // distance from q to the point at that rank (callers keep the points in
  // their own layout). Returns the best squared distance (+inf when the grid
  // is empty) and writes its rank to *rank (the first in visiting order on a
  // tie; untouched when empty); adds the cells and points visited to *work
  // when that is not null. Precondition: q finite.
  template <typename Dist2>
  double NearestSquared(const Vec3& q, Dist2&& dist2, uint32_t* rank, uint64_t* work) const {
    double best2 = std::numeric_limits<double>::infinity();
    if (order_.empty()) return best2;
    int64_t base[3];
    for (int a = 0; a < 3; ++a) base[a] = Coord(q[a], a);
    const int64_t max_ring = std::max({dims_[0], dims_[1], dims_[2]});
    uint64_t visited = 0;
    for (int64_t ring = 0; ring <= max_ring; ++ring) {
      ForEachRingRow(base, ring, [&](uint32_t begin, uint32_t end, uint64_t cells) {
        visited += cells + (end - begin);
        for (uint32_t r = begin; r < end; ++r) {
          const double d2 = dist2(r);
          if (d2 < best2) best2 = d2, *rank = r;
        }
      });
      // Every unvisited point lies beyond one face of the visited box.
      const double bound = std::max(0.0, RingGap(q, base, ring));
      if (best2 <= bound * bound) break;
    }
    if (work) *work += visited;
    return best2;
  }
  // The point index at each rank (the visiting order).
  std::span<const uint32_t> order() const { return order_; }
  // Ranks [*first, *last) of the points in cells (x0 .. x1, y, z); empty when
  // x0 > x1 or the row is outside the grid. x0 and x1 are clamped.
  // Inline: the searches call it for every cell they visit.
  void Row(int64_t x0, int64_t x1, int64_t y, int64_t z, uint32_t* first, uint32_t* last) const {
    x0 = std::max<int64_t>(x0, 0);
    x1 = std::min<int64_t>(x1, dims_[0] - 1);
    if (x0 > x1 || y < 0 || z < 0 || y >= dims_[1] || z >= dims_[2]) {
      *first = *last = 0;
    } else if (!start_.empty()) {
      const size_t row = size_t((z * dims_[1] + y) * dims_[0]);
      *first = start_[row + size_t(x0)];
      *last = start_[row + size_t(x1) + 1];
    } else {
      SparseRow(x0, x1, y, z, first, last);
    }
  }

 private:
  // Row's search of the sorted keys; x0 .. x1, y and z inside the grid.
  void SparseRow(int64_t x0, int64_t x1, int64_t y, int64_t z, uint32_t* first,
                 uint32_t* last) const;

  Vec3 origin_;
  double cell_ = 1;
  int64_t dims_[3] = {1, 1, 1};
  std::vector<uint32_t> order_;
  // Dense: the first rank of cell (x, y, z) at (z * dims_y + y) * dims_x + x,
  // and size() at the end.
  std::vector<uint32_t> start_;
  // Sparse: the cell coordinates of the point at each rank.
  std::vector<int64_t> kx_, ky_, kz_;
};

}  // namespace csrbf

#endif  // CSRBF_FORMAT_CELL_GRID_H_
