#include "fit/subsample/fixed_radius_neighbours.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace csrbf::subsample_internal {
namespace {

// Cell coordinates are packed 21 bits per axis into one sortable key.
constexpr int kAxisBits = 21;
constexpr double kAxisCells = static_cast<double>(1 << kAxisBits);

uint64_t Pack(uint64_t x, uint64_t y, uint64_t z) {
  return (x << (2 * kAxisBits)) | (y << kAxisBits) | z;
}

}  // namespace

NeighbourLists FindNeighbours(std::span<const Vec3> points, double radius) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  NeighbourLists out;
  out.start.assign(n, 0);
  out.count.assign(n, 0);
  if (n == 0) return out;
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
  double cell = radius;
  for (int a = 0; a < 3; ++a) {
    while ((hi[a] - lo[a]) / cell + 3 >= kAxisCells) cell *= 2;
  }
  const double inv_cell = 1.0 / cell;
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (uint32_t i = 0; i < n; ++i) {
    uint64_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = 1 + static_cast<uint64_t>(std::floor((points[i][a] - lo[a]) * inv_cell));
    }
    keyed[i] = {Pack(c[0], c[1], c[2]), i};
  }
  std::sort(keyed.begin(), keyed.end());
  // Runs of equal keys are the occupied cells.
  std::vector<uint64_t> cells;
  std::vector<uint32_t> cell_start;
  for (uint32_t s = 0; s < n; ++s) {
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      cells.push_back(keyed[s].first);
      cell_start.push_back(s);
    }
  }
  cell_start.push_back(n);
  const double inv_radius = 1.0 / radius;
  const double r2 = radius * radius;
  std::vector<uint32_t> found;
  std::vector<std::pair<uint32_t, uint32_t>> ranges;
  const uint64_t mask = (uint64_t{1} << kAxisBits) - 1;
  out.indices.reserve(static_cast<size_t>(n) * 16);
  for (size_t c = 0; c < cells.size(); ++c) {
    ranges.clear();
    const uint64_t cx = cells[c] >> (2 * kAxisBits), cy = (cells[c] >> kAxisBits) & mask,
                   cz = cells[c] & mask;
    for (uint64_t x = cx - 1; x <= cx + 1; ++x) {
      for (uint64_t y = cy - 1; y <= cy + 1; ++y) {
        // The three z-neighbours are consecutive keys: one search finds them.
        const uint64_t first = Pack(x, y, cz - 1), last = Pack(x, y, cz + 1);
        auto it = std::lower_bound(cells.begin(), cells.end(), first);
        for (; it != cells.end() && *it <= last; ++it) {
          const size_t qc = static_cast<size_t>(it - cells.begin());
          ranges.emplace_back(cell_start[qc], cell_start[qc + 1]);
        }
      }
    }
    for (uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
      const uint32_t i = keyed[s].second;
      const Vec3 pi = points[i];
      found.clear();
      for (const auto& [b, e] : ranges) {
        for (uint32_t t = b; t < e; ++t) {
          const uint32_t j = keyed[t].second;
          const double d2 = SquaredDistance(pi, points[j]);
          // Clear cases skip the square root; near the rim the exact test of
          // the contract decides.
          if (j == i || d2 > 1.01 * r2) continue;
          if (d2 < 0.99 * r2 || std::sqrt(d2) * inv_radius < 1.0) found.push_back(j);
        }
      }
      std::sort(found.begin(), found.end());
      out.start[i] = out.indices.size();
      out.count[i] = static_cast<uint32_t>(found.size());
      out.indices.insert(out.indices.end(), found.begin(), found.end());
    }
  }
  out.indices.shrink_to_fit();
  return out;
}

}  // namespace csrbf::subsample_internal
