#include "fit/subsample/fixed_radius_neighbours.h"

namespace csrbf::subsample_internal {

NeighbourGrid::NeighbourGrid(std::span<const Vec3> points, double radius)
    : points_(points), r2_(radius * radius), inv_radius_(1.0 / radius) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  if (n == 0) return;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  // Cells at least as large as the radius, so the 27 cells around a point's
  // cell cover its ball; doubled until every axis fits its bits (only a far
  // outlier forces that, and it costs time, not correctness). One cell of
  // margin on each side keeps the x-1 / x+1 neighbours in range.
  const double axis_cells = static_cast<double>(uint64_t{1} << kAxisBits);
  double cell = radius;
  for (int a = 0; a < 3; ++a) {
    while ((hi[a] - lo[a]) / cell + 3 >= axis_cells) cell *= 2;
  }
  const double inv_cell = 1.0 / cell;
  keyed_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    uint64_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = 1 + static_cast<uint64_t>(std::floor((points[i][a] - lo[a]) * inv_cell));
    }
    keyed_[i] = {Pack(c[0], c[1], c[2]), i};
  }
  std::sort(keyed_.begin(), keyed_.end());
  slot_.resize(n);
  for (uint32_t s = 0; s < n; ++s) {
    slot_[keyed_[s].second] = s;
    if (s == 0 || keyed_[s].first != keyed_[s - 1].first) {
      cells_.push_back(keyed_[s].first);
      cell_start_.push_back(s);
    }
  }
  cell_start_.push_back(n);
}

NeighbourLists FindNeighbours(const NeighbourGrid& grid, uint32_t n) {
  NeighbourLists out;
  out.start.resize(n);
  out.count.resize(n);
  out.indices.reserve(static_cast<size_t>(n) * 16);
  for (uint32_t i = 0; i < n; ++i) {
    out.start[i] = out.indices.size();
    grid.ForEach(i, [&](uint32_t j) { out.indices.push_back(j); });
    // Ascending, so that the sums do not depend on the grid's cell layout.
    std::sort(out.indices.begin() + static_cast<std::ptrdiff_t>(out.start[i]), out.indices.end());
    out.count[i] = static_cast<uint32_t>(out.indices.size() - out.start[i]);
  }
  out.indices.shrink_to_fit();
  return out;
}

}  // namespace csrbf::subsample_internal
