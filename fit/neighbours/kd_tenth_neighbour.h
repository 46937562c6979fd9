// Internal: the squared distances to the kSupportSizeNeighbour-th nearest
// neighbour from a kd-tree, the reference that RecommendedSupportSize sums
// and that the subsampler's grid search (fit/subsample/tenth_neighbour.h)
// reproduces and falls back to.
#ifndef CSRBF_FIT_NEIGHBOURS_KD_TENTH_NEIGHBOUR_H_
#define CSRBF_FIT_NEIGHBOURS_KD_TENTH_NEIGHBOUR_H_

#include <cstddef>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::support_internal {

// For points 0, stride, 2 * stride, ... (input order): the squared distance
// to the kSupportSizeNeighbour-th nearest other point (coincident points
// count at distance 0; with fewer points, to the farthest other; 0 for a
// single point). Preconditions: finite points, stride >= 1.
std::vector<double> KdTreeTenthNeighbourSquaredDistances(std::span<const Vec3> points,
                                                         size_t stride);

}  // namespace csrbf::support_internal

#endif  // CSRBF_FIT_NEIGHBOURS_KD_TENTH_NEIGHBOUR_H_
