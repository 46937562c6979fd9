// Gross outlier detection (outliers.h).
#include "codec/encode/outliers.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace csrbf::encode_internal {
namespace {

// Candidate cells are keyed by 21 bits per axis around the fence box; a
// candidate farther than this many cells away on an axis is a group of its
// own (it is then more than 10^5 scales from the data: no chain reaches it).
constexpr double kMaxCellOffset = double(1 << 20);
constexpr uint64_t kAxisBits = 21;
constexpr uint64_t kIsolated = ~uint64_t{0};

double Quantile(std::vector<double>* v, size_t k) {
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(k), v->end());
  return (*v)[k];
}

}  // namespace

OutlierScan FindGrossOutliers(std::span<const Vec3> points) {
  OutlierScan scan;
  const size_t n = points.size();
  if (n < kOutlierMinPoints) return scan;
  // 1. Quartiles per axis and the isotropic scale.
  Vec3 q1, q3;
  {
    std::vector<double> c(n);
    for (int a = 0; a < 3; ++a) {
      for (size_t i = 0; i < n; ++i) c[i] = points[i][a];
      q1[a] = Quantile(&c, n / 4);
      q3[a] = Quantile(&c, (3 * n) / 4);
    }
  }
  double s = 0;
  for (int a = 0; a < 3; ++a) s = std::max(s, q3[a] - q1[a]);
  // Half the points (or more) on one spot: no scale to measure against.
  if (!(s > 0) || !std::isfinite(s)) return scan;
  scan.scale = s;
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = q1[a] - kOutlierFence * s;
    hi[a] = q3[a] + kOutlierFence * s;
  }
  auto inside = [&](const Vec3& p) {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= lo[a] && p[a] <= hi[a])) return false;
    return true;
  };
  std::vector<uint32_t> candidates;
  for (size_t i = 0; i < n; ++i)
    if (!inside(points[i])) candidates.push_back(static_cast<uint32_t>(i));
  scan.candidates = candidates.size();
  if (candidates.empty()) return scan;

  // 2. The grid: cell (i, j, k) = floor((p - lo) / cell). Cells holding a
  // point inside the fences, in a dense bitmap over the fence box (at most
  // (1 + 2 * fence) / link + 1 = 71 cells per axis).
  const double cell = kOutlierLink * s;
  const double inv_cell = 1.0 / cell;
  int64_t width[3];
  for (int a = 0; a < 3; ++a)
    width[a] = static_cast<int64_t>(std::floor((hi[a] - lo[a]) * inv_cell)) + 1;
  std::vector<uint8_t> core(static_cast<size_t>(width[0] * width[1] * width[2]), 0);
  auto core_at = [&](int64_t x, int64_t y, int64_t z) {
    if (x < 0 || y < 0 || z < 0 || x >= width[0] || y >= width[1] || z >= width[2]) return false;
    return core[static_cast<size_t>((x * width[1] + y) * width[2] + z)] != 0;
  };
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    if (!inside(p)) continue;
    int64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp<int64_t>(static_cast<int64_t>(std::floor((p[a] - lo[a]) * inv_cell)), 0,
                                 width[a] - 1);
    core[static_cast<size_t>((c[0] * width[1] + c[1]) * width[2] + c[2])] = 1;
  }
  // Candidate cells, sorted by key; a candidate beyond kMaxCellOffset cells
  // on some axis is isolated.
  auto key_of = [&](const Vec3& p) {
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor((p[a] - lo[a]) * inv_cell);
      if (!(std::fabs(c) < kMaxCellOffset)) return kIsolated;
      key = (key << kAxisBits) | static_cast<uint64_t>(static_cast<int64_t>(c) + (1 << 20));
    }
    return key;
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed;  // (cell key, input index)
  keyed.reserve(candidates.size());
  for (uint32_t i : candidates) keyed.emplace_back(key_of(points[i]), i);
  std::sort(keyed.begin(), keyed.end());
  // Distinct keyed cells [start[c], start[c + 1]) of `keyed`; every isolated
  // candidate is a cell of its own.
  std::vector<size_t> start;
  for (size_t t = 0; t < keyed.size(); ++t)
    if (t == 0 || keyed[t].first != keyed[t - 1].first || keyed[t].first == kIsolated)
      start.push_back(t);
  const size_t cells = start.size();
  start.push_back(keyed.size());
  auto coords = [&](uint64_t key, int64_t* c) {
    for (int a = 2; a >= 0; --a) {
      c[a] = static_cast<int64_t>(key & ((uint64_t{1} << kAxisBits) - 1)) - (1 << 20);
      key >>= kAxisBits;
    }
  };
  auto find_cell = [&](int64_t x, int64_t y, int64_t z) -> size_t {
    const int64_t c[3] = {x, y, z};
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      if (c[a] < -(1 << 20) || c[a] >= (1 << 20)) return cells;
      key = (key << kAxisBits) | static_cast<uint64_t>(c[a] + (1 << 20));
    }
    auto it = std::lower_bound(keyed.begin(), keyed.end(), std::pair<uint64_t, uint32_t>{key, 0});
    if (it == keyed.end() || it->first != key) return cells;
    // The first entry of a non-isolated key starts its cell.
    const size_t t = static_cast<size_t>(it - keyed.begin());
    return static_cast<size_t>(std::lower_bound(start.begin(), start.begin() + cells, t) -
                               start.begin());
  };
  // 3. Groups: breadth-first over the 26-neighbourhood of candidate cells,
  // a group being connected when any of its cells touches a core cell.
  constexpr uint32_t kUnseen = ~uint32_t{0};
  std::vector<uint32_t> group(cells, kUnseen);
  std::vector<size_t> queue;
  const double max_group = std::max(1.0, kOutlierMaxGroupFraction * static_cast<double>(n));
  for (size_t seed = 0; seed < cells; ++seed) {
    if (group[seed] != kUnseen) continue;
    const uint32_t id = static_cast<uint32_t>(seed);
    group[seed] = id;
    queue.assign(1, seed);
    bool connected = false;
    size_t members = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const size_t c = queue[q];
      members += start[c + 1] - start[c];
      if (keyed[start[c]].first == kIsolated) continue;
      int64_t xyz[3];
      coords(keyed[start[c]].first, xyz);
      for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dz = -1; dz <= 1; ++dz) {
            const int64_t x = xyz[0] + dx, y = xyz[1] + dy, z = xyz[2] + dz;
            connected = connected || core_at(x, y, z);
            const size_t nb = find_cell(x, y, z);
            if (nb < cells && group[nb] == kUnseen) {
              group[nb] = id;
              queue.push_back(nb);
            }
          }
    }
    if (connected || static_cast<double>(members) > max_group) continue;
    for (size_t c : queue)
      for (size_t t = start[c]; t < start[c + 1]; ++t) {
        const Vec3& p = points[keyed[t].second];
        Vec3 out;
        for (int a = 0; a < 3; ++a) out[a] = std::max({0.0, lo[a] - p[a], p[a] - hi[a]});
        // Scaled, so that a distance near the double range does not overflow.
        const double m = std::max({out.x, out.y, out.z});
        if (m > 0) scan.farthest = std::max(scan.farthest, m * Norm((1.0 / m) * out));
        scan.outliers.push_back(keyed[t].second);
      }
  }
  std::sort(scan.outliers.begin(), scan.outliers.end());
  return scan;
}

}  // namespace csrbf::encode_internal
