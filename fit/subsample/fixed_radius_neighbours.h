// All pairs closer than a fixed radius, through a uniform grid of cells of
// that size (a kd-tree query per point was half of the subsampler's time).
// Internal to csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
#define CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::subsample_internal {

// Adjacency: the neighbours of i are indices[start[i] .. start[i] + count[i]),
// ascending, i itself excluded. Lists are stored in grid-cell order (that is
// where they are found), so start is not monotone in i.
struct NeighbourLists {
  std::vector<uint64_t> start;
  std::vector<uint32_t> count;
  std::vector<uint32_t> indices;
};

// j is a neighbour of i when sqrt(SquaredDistance(p_i, p_j)) * (1 / radius)
// < 1, evaluated exactly so; the relation is symmetric because
// SquaredDistance is. Preconditions: finite points, radius > 0, fewer than
// 2^32 points. Memory: O(n) besides the output.
NeighbourLists FindNeighbours(std::span<const Vec3> points, double radius);

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_FIXED_RADIUS_NEIGHBOURS_H_
