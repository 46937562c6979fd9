// The subsampler's 10th-neighbour distances (tenth_neighbour.h) from a
// uniform grid (the subsampler's NeighbourGrid) searched in growing cubes of
// cells: exact, so the result is the same doubles the kd-tree of
// RecommendedSupportSize gives (fit/neighbours: the same squared distances, the
// same k-th smallest), at a fraction of the cost of building the tree. A
// grid only pays where its cells fit the local spacing, so the queries in
// crowded cells go on to grids of half the cell size, then a quarter, ...
// (each query is answered exactly by whichever grid answers it); when the
// scans still exceed a budget (a dense cluster inside a large bounding box
// that no grid can resolve), the kd-tree answers instead, with the same
// result.
#include "fit/subsample/tenth_neighbour.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "csrbf/support_size.h"
#include "fit/subsample/fixed_radius_neighbours.h"
#include "fit/neighbours/kd_tenth_neighbour.h"

namespace csrbf {
namespace {

constexpr size_t kK = kSupportSizeNeighbour + 1;  // the query point itself is counted too

// A cell edge near the 10th-neighbour distance of evenly spread points,
// from the bounding box alone: the spacing of n points filling the box as a
// volume, a plane or a line (the largest of the three, so a flat or thin
// cloud is not given tiny cells). Only speed depends on it.
double GuessCell(std::span<const Vec3> points) {
  const auto [lo, hi] = BoundingBox(points);
  double e[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  std::sort(e, e + 3, [](double a, double b) { return a > b; });
  const double n = static_cast<double>(points.size());
  return std::max({std::cbrt(e[0] * e[1] * e[2] / n), 2.0 * std::sqrt(e[0] * e[1] / n),
                   5.0 * e[0] / n});
}

// The kK smallest of the values offered, ascending (a short insertion list:
// most candidates fail the first comparison).
class SmallestK {
 public:
  void Clear() { size_ = 0; }
  void Offer(double v) {
    if (size_ == kK) {
      if (!(v < v_[kK - 1])) return;
      --size_;
    }
    size_t j = size_;
    for (; j > 0 && v_[j - 1] > v; --j) v_[j] = v_[j - 1];
    v_[j] = v;
    ++size_;
  }
  bool full() const { return size_ == kK; }
  double last() const { return v_[kK - 1]; }

 private:
  double v_[kK];
  size_t size_ = 0;
};

// A query whose 27 cells hold more candidates than this waits for a grid
// of half the cell size (a quarter of the candidates on a surface), so
// that a region sampled far denser than the bounding box suggests (an
// adaptive mesh, or a closed surface in its box) is searched at its own
// scale: on evenly spread points the first grid holds about 100.
constexpr uint64_t kMaxCandidates = 16 * kK;
// At most this many halvings (4^12: a density range far beyond any scan's);
// the last grid answers every query left.
constexpr int kMaxLevels = 12;

// The squared 10th-neighbour distances of the queries still pending
// (d10[q] < 0, query q = point q * stride) through a grid of cells of
// `cell`, those whose cells hold more than kMaxCandidates candidates left
// pending unless `last`; false when the scans exceed `budget` (points plus
// cell columns, counted in *visits over every grid). Queries are answered
// cell by cell (the 27 cells' slot ranges found once per cell); a query
// whose 11th distance is not certain within one cell (sparse regions)
// searches growing cubes. *next_cell: the cell size to try next (0: this
// grid was as fine as it can be, so the next must be the last).
bool GridDistances(std::span<const Vec3> points, size_t stride, double cell, bool last,
                   uint64_t budget, uint64_t* visits, std::vector<double>* d10_out,
                   double* next_cell) {
  const subsample_internal::NeighbourGrid grid(points, cell);
  // A grid the constructor had to coarsen (a far outlier) cannot be refined.
  *next_cell = grid.cell_size() < cell * 1.5 ? cell / 2 : 0;
  // Points outside the cube of radius r are farther than r cells, less a
  // margin far above the rounding of the cell coordinates.
  const double reach = grid.cell_size() * (1.0 - 1e-6);
  std::vector<double>& d10 = *d10_out;
  std::vector<uint32_t> uncertain;  // queries for the growing cubes
  SmallestK best;
  grid.ForEachCell([&](size_t c, uint32_t first, uint32_t end, const uint32_t* lo,
                       const uint32_t* hi) {
    if (*visits > budget) return;  // the kd-tree takes over: stop scanning
    uint64_t candidates = 0;
    for (int r = 0; r < 9; ++r) candidates += hi[r] - lo[r];
    if (!last && candidates > kMaxCandidates) return;  // for a finer grid
    const Vec3 corner = grid.cell_corner(c);
    const double edge = grid.cell_size();
    const double margin = 1e-6 * edge;  // far above the binning's rounding
    for (uint32_t s = first; s < end; ++s) {
      if (*visits > budget) return;
      const uint32_t i = grid.item(s);
      if (i % stride != 0 || d10[i / stride] >= 0) continue;
      const Vec3 p = grid.sorted_point(s);
      // Gaps from p to the columns on either side (x and y), shrunk by the
      // margin: every point of a column is at least that far from p.
      const double gx[3] = {std::max(0.0, p.x - corner.x - margin), 0.0,
                            std::max(0.0, corner.x + edge - p.x - margin)};
      const double gy[3] = {std::max(0.0, p.y - corner.y - margin), 0.0,
                            std::max(0.0, corner.y + edge - p.y - margin)};
      best.Clear();
      // The own column first, so that the bound prunes the others.
      constexpr int kOrder[9] = {4, 1, 3, 5, 7, 0, 2, 6, 8};
      for (int r : kOrder) {
        if (best.full()) {
          const double g = gx[r / 3] * gx[r / 3] + gy[r % 3] * gy[r % 3];
          if (g > best.last()) continue;
        }
        for (uint32_t t = lo[r]; t < hi[r]; ++t) best.Offer(SquaredDistance(p, grid.sorted_point(t)));
        *visits += hi[r] - lo[r];
      }
      if (best.full() && best.last() <= reach * reach) {
        d10[i / stride] = best.last();
      } else {
        uncertain.push_back(i);
      }
    }
  });
  if (*visits > budget) return false;
  for (const uint32_t i : uncertain) {
    for (uint64_t r = 2;; ++r) {
      best.Clear();
      uint64_t cube = 0;
      grid.ForEachInCube(i, r, [&](double v) {
        best.Offer(v);
        ++cube;
      });
      *visits += cube + (2 * r + 1) * (2 * r + 1);  // points and column searches
      if (*visits > budget) return false;
      // n >= kK: a large enough cube holds kK points.
      const double bound = static_cast<double>(r) * reach;
      if (best.full() && (best.last() <= bound * bound || r >= grid.max_coordinate())) {
        d10[i / stride] = best.last();
        break;
      }
    }
  }
  return true;
}

bool AllAnswered(const std::vector<double>& d10) {
  return std::none_of(d10.begin(), d10.end(), [](double d) { return d < 0; });
}

// Every query's distance through grids of cells `cell`, cell / 2, ...
// (GridDistances), or nothing when the scans exceed `budget`.
// `d10`: one entry per query, the pending ones negative.
std::vector<double> MultiGridDistances(std::span<const Vec3> points, size_t stride, double cell,
                                       uint64_t budget, std::vector<double> d10) {
  if (AllAnswered(d10)) return d10;
  uint64_t visits = 0;
  bool finest = false;  // no finer grid can be built: this one answers all
  for (int level = 0;; ++level) {
    double next_cell = 0;
    const bool last = finest || level + 1 == kMaxLevels;
    if (!GridDistances(points, stride, cell, last, budget, &visits, &d10, &next_cell)) return {};
    if (last || AllAnswered(d10)) break;
    if (next_cell > 0) {
      cell = next_cell;
    } else {
      finest = true;
    }
  }
  return d10;
}

}  // namespace

std::vector<double> subsample_internal::TenthNeighbourSquaredDistances(
    std::span<const Vec3> points, size_t stride, std::vector<double> known) {
  std::vector<double> d2;
  const size_t queries = (points.size() + stride - 1) / stride;
  if (known.size() != queries) known.assign(queries, -1.0);
  const double cell = points.size() >= kK ? GuessCell(points) : 0.0;
  if (cell > 0 && std::isfinite(cell)) {
    // ~100 candidates per query on scans; 40x that means the grid does not fit.
    d2 = MultiGridDistances(points, stride, cell, 4096 * static_cast<uint64_t>(queries),
                            std::move(known));
  }
  // Also: all points coincide (cell 0), or fewer than kK points.
  if (d2.size() != queries)
    d2 = support_internal::KdTreeTenthNeighbourSquaredDistances(points, stride);
  return d2;
}

}  // namespace csrbf
