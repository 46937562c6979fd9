// The uniform grid of cell_grid.h: a stable counting sort into a table of
// run starts (dense), or a sort of the cell coordinates (sparse).
#include "format/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

namespace csrbf {

CellGrid::CellGrid(std::span<const Vec3> points, double cell, uint64_t dense_cells) : cell_(cell) {
  const size_t n = points.size();
  Vec3 top;
  if (n > 0) origin_ = top = points[0];
  for (const Vec3& p : points) {
    for (int a = 0; a < 3; ++a) {
      origin_[a] = std::min(origin_[a], p[a]);
      top[a] = std::max(top[a], p[a]);
    }
  }
  // Coord is monotone, so the largest coordinate is that of the largest
  // value (found with the axes fully open: Coord clamps to dims_ - 1).
  for (int a = 0; a < 3; ++a) {
    dims_[a] = kMaxCells;
    dims_[a] = Coord(top[a], a) + 1;
  }
  order_.resize(n);
  // Compared as doubles: each factor is at most 2^40, so the product is exact
  // enough to compare and cannot overflow.
  const double cells = double(dims_[0]) * double(dims_[1]) * double(dims_[2]);
  if (cells <= double(dense_cells)) {
    const size_t total = size_t(dims_[0] * dims_[1] * dims_[2]);
    std::vector<uint32_t> cell_of(n);
    start_.assign(total + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      const Vec3& p = points[i];
      cell_of[i] = uint32_t((Coord(p.z, 2) * dims_[1] + Coord(p.y, 1)) * dims_[0] + Coord(p.x, 0));
      ++start_[cell_of[i] + 1];
    }
    for (size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < n; ++i) order_[fill[cell_of[i]]++] = uint32_t(i);  // stable
    return;
  }
  std::vector<int64_t> kx(n), ky(n), kz(n);
  for (size_t i = 0; i < n; ++i) {
    kx[i] = Coord(points[i].x, 0);
    ky[i] = Coord(points[i].y, 1);
    kz[i] = Coord(points[i].z, 2);
  }
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
    return std::tie(kz[a], ky[a], kx[a], a) < std::tie(kz[b], ky[b], kx[b], b);
  });
  kx_.resize(n);
  ky_.resize(n);
  kz_.resize(n);
  for (size_t q = 0; q < n; ++q) {
    kx_[q] = kx[order_[q]];
    ky_[q] = ky[order_[q]];
    kz_[q] = kz[order_[q]];
  }
}

double CellGrid::SupportCell(double reach, const Vec3& lo, const Vec3& hi, size_t m) {
  const double budget = std::max<double>(4.0 * static_cast<double>(m), 4096.0);
  // The spans are finite, so every count is finite or +inf, never NaN, and
  // the loop ends once the cell reaches span / 15 (at most 16 cells per
  // axis): after at most about 6,500 steps even from the smallest reach. A
  // subnormal cell of a few units in the last place rounds a 1.25 step back
  // to itself; it then grows by one unit.
  double cell = reach;
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::floor((hi[a] - lo[a]) / cell) + 1.0;
    if (total <= budget) return cell;
    const double grown = cell * 1.25;
    cell = grown > cell ? grown : std::nextafter(cell, std::numeric_limits<double>::infinity());
  }
}

void CellGrid::SparseRow(int64_t x0, int64_t x1, int64_t y, int64_t z, uint32_t* first,
                         uint32_t* last) const {
  // The first rank whose key (z, y, x) is not below (z, y, x_end).
  auto end_of = [&](int64_t x_end) {
    size_t lo = 0, hi = order_.size();
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      const bool below = std::tie(kz_[mid], ky_[mid], kx_[mid]) < std::tie(z, y, x_end);
      lo = below ? mid + 1 : lo;
      hi = below ? hi : mid;
    }
    return uint32_t(lo);
  };
  *first = end_of(x0);
  *last = end_of(x1 + 1);
}

}  // namespace csrbf
