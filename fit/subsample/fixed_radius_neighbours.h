// All pairs closer than a fixed radius, through a uniform grid of cells of
// (at least) that size: a kd-tree query per point was half of the
// subsampler's time. Internal to csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
#define CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::subsample_internal {

struct NeighbourLists;

// j is a neighbour of i when j != i and
// sqrt(SquaredDistance(p_i, p_j)) * (1 / radius) < 1, evaluated exactly so;
// the relation is symmetric because SquaredDistance is. Preconditions: finite
// points, radius > 0, fewer than 2^32 points. Memory: 24 bytes per point.
class NeighbourGrid {
 public:
  NeighbourGrid(std::span<const Vec3> points, double radius);

  uint32_t size() const { return static_cast<uint32_t>(slot_.size()); }
  // Slots number the points in cell order (spatially coherent): slot(i) of
  // input index i, and item(s) the input index at slot s.
  uint32_t slot(uint32_t i) const { return slot_[i]; }
  uint32_t item(uint32_t s) const { return keyed_[s].second; }

  // Calls f(j) for every neighbour j of i, in a deterministic order (by cell,
  // then by index).
  template <typename F>
  void ForEach(uint32_t i, F&& f) const {
    ForEachInBlock(i, [&](uint32_t j, double d2) {
      if (j != i && Within(d2)) f(j);
    });
  }

  // Calls f(j, SquaredDistance(p_i, p_j)) for every point j (i included) of
  // the 3 x 3 x 3 cells around i's cell: all points closer than the radius,
  // and maybe more.
  template <typename F>
  void ForEachInBlock(uint32_t i, F&& f) const {
    const Vec3 pi = points_[i];
    const uint64_t key = keyed_[slot_[i]].first;
    const uint64_t cx = key >> (2 * kAxisBits), cy = (key >> kAxisBits) & kMask, cz = key & kMask;
    for (uint64_t x = cx - 1; x <= cx + 1; ++x) {
      for (uint64_t y = cy - 1; y <= cy + 1; ++y) {
        // The three z-neighbours are consecutive keys: one search finds them.
        const uint64_t last = Pack(x, y, cz + 1);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), Pack(x, y, cz - 1));
        for (; it != cells_.end() && *it <= last; ++it) {
          const size_t c = static_cast<size_t>(it - cells_.begin());
          for (uint32_t t = cell_start_[c]; t < cell_start_[c + 1]; ++t) {
            const uint32_t j = keyed_[t].second;
            f(j, SquaredDistance(pi, points_[j]));
          }
        }
      }
    }
  }

 private:
  friend NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours);

  // The contract's test, sqrt(d2) * (1 / radius) < 1; clear cases skip the
  // square root, near the rim the exact test decides.
  bool Within(double d2) const {
    if (d2 > 1.01 * r2_) return false;
    return d2 < 0.99 * r2_ || std::sqrt(d2) * inv_radius_ < 1.0;
  }

  static constexpr int kAxisBits = 21;
  static constexpr uint64_t kMask = (uint64_t{1} << kAxisBits) - 1;
  static uint64_t Pack(uint64_t x, uint64_t y, uint64_t z) {
    return (x << (2 * kAxisBits)) | (y << kAxisBits) | z;
  }

  std::span<const Vec3> points_;
  double r2_ = 0, inv_radius_ = 0;
  std::vector<std::pair<uint64_t, uint32_t>> keyed_;  // (cell key, index), sorted
  std::vector<uint32_t> slot_;                        // i -> position in keyed_
  std::vector<uint64_t> cells_;                       // occupied cell keys, sorted
  std::vector<uint32_t> cell_start_;                  // cell c = keyed_[start[c], start[c+1])
};

// Stored adjacency in slot space (NeighbourGrid::slot): the neighbours of
// slot s are the slots indices[start[s] .. start[s + 1]), in ascending order
// of their input index. start has n + 1 entries.
struct NeighbourLists {
  std::vector<uint64_t> start;
  std::vector<uint32_t> indices;
};

// The same relation as NeighbourGrid::ForEach, cell by cell: the 9 slot ranges
// around a cell (its three z-neighbours are consecutive keys, hence one range
// of the sorted points) are found once per cell, not once per point, and the
// candidates are scanned in a cell-ordered copy of the positions.
// `mean_neighbours` (EstimateMeanNeighbours) sizes the allocation.
NeighbourLists FindNeighbours(const NeighbourGrid& grid, double mean_neighbours);

// Mean neighbour count (self excluded) over every ceil(n / 1024)-th point.
double EstimateMeanNeighbours(const NeighbourGrid& grid);

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
