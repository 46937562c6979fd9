// All pairs closer than a fixed radius, through a uniform grid of cells of
// (at least) that size: a kd-tree query per point was half of the
// subsampler's time. Also the grid behind RecommendedSupportSize's exact
// 10th-neighbour search (ForEachCell, ForEachInCube). Internal to
// csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
#define CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::subsample_internal {

struct NeighbourLists;

// The largest double d2 with sqrt(d2) * inv_radius < 1. sqrt and the product
// are correctly rounded, hence monotone in d2, so for every d2 >= 0 (and
// +inf): sqrt(d2) * inv_radius < 1 exactly when d2 <= RadiusThreshold(...).
// The candidate scans then test with one comparison, without a branch on
// the rim. Precondition: inv_radius > 0 and finite.
double RadiusThreshold(double inv_radius);

// j is a neighbour of i when j != i and
// sqrt(SquaredDistance(p_i, p_j)) * (1 / radius) < 1, evaluated exactly so;
// the relation is symmetric because SquaredDistance is. Preconditions: finite
// points, radius > 0, fewer than 2^32 points. Memory: about 40 bytes per
// point (up to 20 more while the constructor sorts).
class NeighbourGrid {
 public:
  NeighbourGrid(std::span<const Vec3> points, double radius);

  uint32_t size() const { return static_cast<uint32_t>(slot_.size()); }
  // Slots number the points in cell order (spatially coherent): slot(i) of
  // input index i, and item(s) the input index at slot s.
  uint32_t slot(uint32_t i) const { return slot_[i]; }
  uint32_t item(uint32_t s) const { return item_[s]; }
  // The position at slot s (the input's point item(s)).
  const Vec3& sorted_point(uint32_t s) const { return pos_[s]; }
  // Moves the slot -> input index table out (item() is unusable after).
  std::vector<uint32_t> ReleaseItems() { return std::move(item_); }

  // The cell edge (>= the radius; larger only when an outlier stretches the
  // bounding box) and the largest cell coordinate on any axis.
  double cell_size() const { return cell_; }
  uint64_t max_coordinate() const { return max_coordinate_; }

  // Calls f(SquaredDistance(p_i, p_j)) for every point j (i included) of the
  // (2r + 1)^3 cells around i's cell, clipped to the grid. Every point left
  // out is farther from p_i than r * cell_size() (up to rounding of the cell
  // coordinates, about 1e-9 cells); r >= max_coordinate() visits them all.
  template <typename F>
  void ForEachInCube(uint32_t i, uint64_t r, F&& f) const {
    const Vec3 pi = pos_[slot_[i]];
    const uint64_t key = key_[slot_[i]];
    const uint64_t cx = key >> (2 * kAxisBits), cy = (key >> kAxisBits) & kMask, cz = key & kMask;
    auto lo = [&](uint64_t c) { return c > r ? c - r : 0; };
    auto hi = [&](uint64_t c) { return std::min(c + r, kMask); };
    for (uint64_t x = lo(cx); x <= hi(cx); ++x) {
      for (uint64_t y = lo(cy); y <= hi(cy); ++y) {
        auto a = std::lower_bound(cells_.begin(), cells_.end(), Pack(x, y, lo(cz)));
        auto b = std::upper_bound(a, cells_.end(), Pack(x, y, hi(cz)));
        if (a == b) continue;
        const uint32_t first = cell_start_[static_cast<size_t>(a - cells_.begin())];
        const uint32_t last = cell_start_[static_cast<size_t>(b - cells_.begin())];
        for (uint32_t t = first; t < last; ++t) f(SquaredDistance(pi, pos_[t]));
      }
    }
  }

  // Calls f(c, s_first, s_last, lo, hi) for every occupied cell c: its
  // points are the slots [s_first, s_last), and the points of the column of
  // three z-consecutive cells at (x + dx, y + dy) are the slots
  // [lo[r], hi[r]), r = 3 * (dx + 1) + (dy + 1) (possibly empty).
  //
  // The column bounds of cell c are its key plus a constant per column (the
  // one-cell margin keeps every field in range), so they rise with c: 18
  // cursors that only move forward find them, O(cells) in all, instead of
  // 18 binary searches per cell.
  template <typename F>
  void ForEachCell(F&& f) const {
    const size_t cells = cells_.size();
    const uint64_t* keys = cells_.data();
    uint64_t lo_off[9], hi_off[9];  // bound = key - lo_off (unsigned), key + hi_off
    size_t a[9], b[9];
    for (int r = 0; r < 9; ++r) {
      const uint64_t dx = static_cast<uint64_t>(r / 3), dy = static_cast<uint64_t>(r % 3);
      // (x + dx - 1, y + dy - 1, z - 1) and (x + dx - 1, y + dy - 1, z + 1)
      // relative to (x, y, z), as unsigned offsets added modulo 2^64.
      lo_off[r] = Pack(dx, dy, 0) - Pack(1, 1, 1);
      hi_off[r] = Pack(dx, dy, 1) - Pack(1, 1, 0);
      a[r] = b[r] = 0;
    }
    for (size_t c = 0; c < cells; ++c) {
      uint32_t lo[9], hi[9];
      for (int r = 0; r < 9; ++r) {
        const uint64_t first = keys[c] + lo_off[r], last = keys[c] + hi_off[r];
        while (a[r] < cells && keys[a[r]] < first) ++a[r];
        if (b[r] < a[r]) b[r] = a[r];
        while (b[r] < cells && keys[b[r]] <= last) ++b[r];
        lo[r] = cell_start_[a[r]];
        hi[r] = cell_start_[b[r]];
      }
      f(c, cell_start_[c], cell_start_[c + 1], lo, hi);
    }
  }
  // The low corner of occupied cell c (as computed: within about 1e-9 cells
  // of the boundary its points were binned by).
  Vec3 cell_corner(size_t c) const {
    const uint64_t key = cells_[c];
    const double x = static_cast<double>((key >> (2 * kAxisBits)) - 1);
    const double y = static_cast<double>(((key >> kAxisBits) & kMask) - 1);
    const double z = static_cast<double>((key & kMask) - 1);
    return {origin_.x + x * cell_, origin_.y + y * cell_, origin_.z + z * cell_};
  }

  // Calls f(j) for every neighbour j of i, in a deterministic order (by cell,
  // then by index).
  template <typename F>
  void ForEach(uint32_t i, F&& f) const {
    ForEachInBlock(i, [&](uint32_t j, double d2) {
      if (j != i && d2 <= d2_max_) f(j);
    });
  }

  // Calls f(j, SquaredDistance(p_i, p_j)) for every point j (i included) of
  // the 3 x 3 x 3 cells around i's cell: all points closer than the radius,
  // and maybe more.
  template <typename F>
  void ForEachInBlock(uint32_t i, F&& f) const {
    const Vec3 pi = pos_[slot_[i]];
    const uint64_t key = key_[slot_[i]];
    const uint64_t cx = key >> (2 * kAxisBits), cy = (key >> kAxisBits) & kMask, cz = key & kMask;
    for (uint64_t x = cx - 1; x <= cx + 1; ++x) {
      for (uint64_t y = cy - 1; y <= cy + 1; ++y) {
        // The three z-neighbours are consecutive keys: one search finds them.
        const uint64_t last = Pack(x, y, cz + 1);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), Pack(x, y, cz - 1));
        for (; it != cells_.end() && *it <= last; ++it) {
          const size_t c = static_cast<size_t>(it - cells_.begin());
          for (uint32_t t = cell_start_[c]; t < cell_start_[c + 1]; ++t) {
            f(item_[t], SquaredDistance(pi, pos_[t]));
          }
        }
      }
    }
  }

 private:
  friend NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours,
                                       int64_t* phi_sums, size_t phi_stride, int frac_bits);

  static constexpr int kAxisBits = 21;
  static constexpr uint64_t kMask = (uint64_t{1} << kAxisBits) - 1;
  static uint64_t Pack(uint64_t x, uint64_t y, uint64_t z) {
    return (x << (2 * kAxisBits)) | (y << kAxisBits) | z;
  }

  double inv_radius_ = 0;            // 1 / radius
  double d2_max_ = 0;                // RadiusThreshold(1 / radius)
  double cell_ = 0;
  Vec3 origin_{0, 0, 0};  // the bounding box's low corner
  uint64_t max_coordinate_ = 0;
  std::vector<uint64_t> key_;        // slot -> cell key, ascending
  std::vector<uint32_t> item_;       // slot -> input index (ascending within a cell)
  std::vector<uint32_t> slot_;       // input index -> slot
  std::vector<Vec3> pos_;            // slot -> position
  std::vector<uint64_t> cells_;      // occupied cell keys, sorted
  std::vector<uint32_t> cell_start_; // cell c = slots [start[c], start[c+1])
};

// Stored adjacency in slot space (NeighbourGrid::slot): the neighbours of
// slot s are the slots indices[start[s] .. start[s + 1]), in ascending slot
// order. start has n + 1 entries.
struct NeighbourLists {
  std::vector<uint64_t> start;
  std::vector<uint32_t> indices;
};

// The same relation as NeighbourGrid::ForEach, cell by cell: the 9 slot ranges
// around a cell (its three z-neighbours are consecutive keys, hence one range
// of the sorted points) are found once per cell, not once per point, and the
// candidates are scanned in the cell-ordered positions.
// `mean_neighbours` (EstimateMeanNeighbours) sizes the allocation.
// With `phi_sums`, also phi_sums[s * phi_stride] = the sum over s and its
// neighbours t of PhiFixed(sqrt(SquaredDistance(p_s, p_t)) * (1 / radius),
// 2^frac_bits) (wendland_c2.h): the subsampler's initial S_i in fixed point
// (the point itself counts 2^frac_bits), computed while the neighbours'
// positions are still in cache, and written in place (a field of the
// caller's per-point records, hence the stride, in int64s). The caller
// bounds frac_bits so that no sum overflows (FixedFracBits).
NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours,
                              int64_t* phi_sums = nullptr, size_t phi_stride = 1,
                              int frac_bits = 0);

// Mean neighbour count (self excluded) over every ceil(n / 1024)-th point.
double EstimateMeanNeighbours(const NeighbourGrid& grid);

// The same sample's counts N (self excluded), summarized: the mean, the
// median, and the neighbour count seen per visited neighbour,
// sum N^2 / sum N (what one removal costs on average when the crowded
// points go first: on a scan about the mean, on an adaptive mesh that of
// its densest part; 0 when no sampled point has a neighbour).
struct NeighbourSample {
  double mean = 0;
  uint32_t median = 0;
  double visit_weighted = 0;
};
NeighbourSample SampleNeighbours(const NeighbourGrid& grid);
// The same summary of the counts of points 0..n-1 that count_of(i) gives
// (SampleNeighbours' sample of input indices, in its order).
NeighbourSample SampleCounts(uint32_t n, const std::function<uint32_t(uint32_t)>& count_of);

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
