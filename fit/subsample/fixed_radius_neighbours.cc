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

NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours) {
  const uint32_t n = grid.size();
  NeighbourLists out;
  out.start.resize(static_cast<size_t>(n) + 1);
  if (n == 0) return out;
  out.indices.reserve(static_cast<size_t>(1.1 * mean_neighbours * n) + 16);
  // Positions in slot (cell) order: the candidate scans below read memory
  // sequentially instead of jumping through the input.
  std::vector<Vec3> pos(n);
  for (uint32_t s = 0; s < n; ++s) pos[s] = grid.points_[grid.keyed_[s].second];
  const size_t cells = grid.cells_.size();
  for (size_t c = 0; c < cells; ++c) {
    const uint64_t key = grid.cells_[c];
    const uint64_t cx = key >> (2 * NeighbourGrid::kAxisBits);
    const uint64_t cy = (key >> NeighbourGrid::kAxisBits) & NeighbourGrid::kMask;
    const uint64_t cz = key & NeighbourGrid::kMask;
    uint32_t lo[9], hi[9];
    int ranges = 0;
    for (uint64_t x = cx - 1; x <= cx + 1; ++x) {
      for (uint64_t y = cy - 1; y <= cy + 1; ++y) {
        const uint64_t first = NeighbourGrid::Pack(x, y, cz - 1);
        const uint64_t last = NeighbourGrid::Pack(x, y, cz + 1);
        auto a = std::lower_bound(grid.cells_.begin(), grid.cells_.end(), first);
        auto b = std::upper_bound(a, grid.cells_.end(), last);
        if (a == b) continue;
        lo[ranges] = grid.cell_start_[static_cast<size_t>(a - grid.cells_.begin())];
        hi[ranges] = grid.cell_start_[static_cast<size_t>(b - grid.cells_.begin())];
        ++ranges;
      }
    }
    for (uint32_t s = grid.cell_start_[c]; s < grid.cell_start_[c + 1]; ++s) {
      out.start[s] = out.indices.size();
      const Vec3 ps = pos[s];
      for (int r = 0; r < ranges; ++r) {
        for (uint32_t t = lo[r]; t < hi[r]; ++t) {
          if (t != s && grid.Within(SquaredDistance(ps, pos[t]))) {
            out.indices.push_back(grid.keyed_[t].second);
          }
        }
      }
      // Ascending input index, so that the sums do not depend on the grid's
      // cell layout; then as slots.
      const auto first = out.indices.begin() + static_cast<std::ptrdiff_t>(out.start[s]);
      std::sort(first, out.indices.end());
      for (auto it = first; it != out.indices.end(); ++it) *it = grid.slot_[*it];
    }
  }
  out.start[n] = out.indices.size();
  out.indices.shrink_to_fit();
  return out;
}

double EstimateMeanNeighbours(const NeighbourGrid& grid) {
  const uint32_t n = grid.size();
  if (n == 0) return 0;
  uint64_t sampled = 0, sample_count = 0;
  for (uint32_t i = 0; i < n; i += std::max<uint32_t>(1, n / 1024)) {
    grid.ForEach(i, [&](uint32_t) { ++sampled; });
    ++sample_count;
  }
  return static_cast<double>(sampled) / static_cast<double>(sample_count);
}

}  // namespace csrbf::subsample_internal
