#include "fit/subsample/fixed_radius_neighbours.h"

#include "fit/subsample/wendland_c2.h"

#include <bit>
#include <limits>

namespace csrbf::subsample_internal {

double RadiusThreshold(double inv_radius) {
  // Binary search over the bit patterns of the non-negative doubles, which
  // are ordered as the values are; f(0) = 0 < 1 and f(+inf) = inf.
  auto inside = [&](uint64_t bits) { return std::sqrt(std::bit_cast<double>(bits)) * inv_radius < 1.0; };
  uint64_t lo = 0;                                                         // inside
  uint64_t hi = std::bit_cast<uint64_t>(std::numeric_limits<double>::infinity());  // outside
  while (hi - lo > 1) {
    const uint64_t mid = lo + (hi - lo) / 2;
    if (inside(mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::bit_cast<double>(lo);
}

NeighbourGrid::NeighbourGrid(std::span<const Vec3> points, double radius)
    : inv_radius_(1.0 / radius), d2_max_(RadiusThreshold(1.0 / radius)) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  if (n == 0) return;
  const auto [lo, hi] = BoundingBox(points);
  // Cells at least as large as the radius, so the 27 cells around a point's
  // cell cover its ball; doubled until every axis fits its bits (only a far
  // outlier forces that, and it costs time, not correctness). One cell of
  // margin on each side keeps the x-1 / x+1 neighbours in range.
  const double axis_cells = static_cast<double>(uint64_t{1} << kAxisBits);
  double cell = radius;
  for (int a = 0; a < 3; ++a) {
    while ((hi[a] - lo[a]) / cell + 3 >= axis_cells) cell *= 2;
  }
  cell_ = cell;
  origin_ = lo;
  const double inv_cell = 1.0 / cell;
  key_.resize(n);
  uint64_t top[3] = {0, 0, 0};  // the largest coordinate per axis
  for (uint32_t i = 0; i < n; ++i) {
    uint64_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = 1 + static_cast<uint64_t>(std::floor((points[i][a] - lo[a]) * inv_cell));
      top[a] = std::max(top[a], c[a]);
    }
    key_[i] = Pack(c[0], c[1], c[2]);  // by input index for now
  }
  max_coordinate_ = std::max({top[0], top[1], top[2]});
  // Slots: the points sorted by (key, input index), by a stable LSD radix
  // sort of the dense cell number (x * Y + y) * Z + z, which orders as the
  // packed key does, starting from input order.
  {
    const uint64_t ny = top[1] + 1, nz = top[2] + 1;
    std::vector<uint64_t> dense(n);
    uint64_t dense_max = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const uint64_t k = key_[i];
      dense[i] = ((k >> (2 * kAxisBits)) * ny + ((k >> kAxisBits) & kMask)) * nz + (k & kMask);
      dense_max = std::max(dense_max, dense[i]);
    }
    item_.resize(n);
    for (uint32_t i = 0; i < n; ++i) item_[i] = i;
    std::vector<uint32_t> next(n);
    constexpr int kDigitBits = 11;
    constexpr size_t kBuckets = size_t{1} << kDigitBits;
    std::vector<uint32_t> count(kBuckets + 1);
    const int bits = std::bit_width(dense_max);
    for (int shift = 0; shift < bits; shift += kDigitBits) {
      std::fill(count.begin(), count.end(), 0);
      for (uint32_t i = 0; i < n; ++i) ++count[((dense[item_[i]] >> shift) & (kBuckets - 1)) + 1];
      for (size_t d = 1; d <= kBuckets; ++d) count[d] += count[d - 1];
      for (uint32_t i = 0; i < n; ++i) {
        next[count[(dense[item_[i]] >> shift) & (kBuckets - 1)]++] = item_[i];
      }
      item_.swap(next);
    }
  }
  {
    std::vector<uint64_t> by_input = std::move(key_);
    key_.resize(n);
    for (uint32_t s = 0; s < n; ++s) key_[s] = by_input[item_[s]];
  }
  slot_.resize(n);
  pos_.resize(n);
  for (uint32_t s = 0; s < n; ++s) {
    slot_[item_[s]] = s;
    pos_[s] = points[item_[s]];
    if (s == 0 || key_[s] != key_[s - 1]) {
      cells_.push_back(key_[s]);
      cell_start_.push_back(s);
    }
  }
  cell_start_.push_back(n);
}

NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours,
                              int64_t* phi_sums, size_t phi_stride, int frac_bits) {
  const uint32_t n = grid.size();
  NeighbourLists out;
  out.start.resize(static_cast<size_t>(n) + 1);
  if (n == 0) return out;
  out.indices.reserve(static_cast<size_t>(1.1 * mean_neighbours * n) + 16);
  const double d2_max = grid.d2_max_;
  const double inv_radius = grid.inv_radius_;
  const double scale = std::ldexp(1.0, frac_bits);
  const int64_t self_term = PhiFixed(0.0, scale);  // the point itself
  const Vec3* pos = grid.pos_.data();
  std::vector<uint32_t> buf;  // one point's neighbours, as slots
  if (phi_sums) {
    for (uint32_t s = 0; s < n; ++s) phi_sums[s * phi_stride] = self_term;  // the point itself
  }
  grid.ForEachCell([&](size_t, uint32_t first, uint32_t last, const uint32_t* lo,
                       const uint32_t* hi) {
    size_t candidates = 0;
    for (int r = 0; r < 9; ++r) candidates += hi[r] - lo[r];
    if (buf.size() < candidates) buf.resize(candidates);
    uint32_t* const b = buf.data();
    for (uint32_t s = first; s < last; ++s) {
      out.start[s] = out.indices.size();
      const Vec3 ps = pos[s];
      // Branch-free: every candidate is written, the count advances only
      // for the ones inside (RadiusThreshold), s itself excluded. Slot
      // order: the integer sums do not depend on the order of their terms.
      size_t w = 0;
      for (int r = 0; r < 9; ++r) {
        for (uint32_t t = lo[r]; t < hi[r]; ++t) {
          b[w] = t;
          w += int(SquaredDistance(ps, pos[t]) <= d2_max) & int(t != s);
        }
      }
      out.indices.insert(out.indices.end(), b, b + w);
      if (phi_sums) {
        // Each pair's term once, added to both ends (the relation and the
        // term are symmetric, integer addition is order-free): s collects
        // the terms of its later neighbours and hands each to the neighbour,
        // whose own scan skips the earlier s.
        int64_t acc = phi_sums[s * phi_stride];
        for (size_t e = 0; e < w; ++e) {
          const uint32_t t = b[e];
          if (t < s) continue;
          const int64_t q = PhiFixed(std::sqrt(SquaredDistance(ps, pos[t])) * inv_radius, scale);
          acc += q;
          phi_sums[t * phi_stride] += q;
        }
        phi_sums[s * phi_stride] = acc;
      }
    }
  });
  out.start[n] = out.indices.size();
  // The reserve is an estimate: give back a large overshoot only (a copy).
  if (out.indices.capacity() > out.indices.size() + out.indices.size() / 4 + 1024) {
    out.indices.shrink_to_fit();
  }
  return out;
}

double EstimateMeanNeighbours(const NeighbourGrid& grid) { return SampleNeighbours(grid).mean; }

NeighbourSample SampleNeighbours(const NeighbourGrid& grid) {
  return SampleCounts(grid.size(), [&](uint32_t i) {
    uint32_t c = 0;
    grid.ForEach(i, [&](uint32_t) { ++c; });
    return c;
  });
}

NeighbourSample SampleCounts(uint32_t n, const std::function<uint32_t(uint32_t)>& count_of) {
  NeighbourSample out;
  if (n == 0) return out;
  std::vector<uint32_t> counts;
  double sum = 0, sum_squares = 0;
  for (uint32_t i = 0; i < n; i += std::max<uint32_t>(1, n / 1024)) {
    const uint32_t c = count_of(i);
    counts.push_back(c);
    sum += c;
    sum_squares += static_cast<double>(c) * c;
  }
  out.mean = sum / static_cast<double>(counts.size());
  out.visit_weighted = sum > 0 ? sum_squares / sum : 0;
  const size_t mid = counts.size() / 2;
  std::nth_element(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(mid), counts.end());
  out.median = counts[mid];
  return out;
}

}  // namespace csrbf::subsample_internal
