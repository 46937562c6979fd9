// Exact distances to the kSupportSizeNeighbour-th nearest neighbour for the
// subsampler's density weights (SubsampleOptions::density_exponent: each
// point's own): the same doubles RecommendedSupportSize averages
// (fit/support), found faster. Internal to csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_TENTH_NEIGHBOUR_H_
#define CSRBF_FIT_SUBSAMPLE_TENTH_NEIGHBOUR_H_

#include <cstddef>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::subsample_internal {

// For points 0, stride, 2 * stride, ... (input order), the squared distance
// to the kSupportSizeNeighbour-th nearest other point (coincident points
// count at distance 0; with fewer points than that, to the farthest other,
// 0 for a single point): the same doubles as a kd-tree's k-nearest search
// (SquaredDistance, the same k-th smallest), found in a uniform grid, or in
// the kd-tree itself when the grid's cells would hold too many points.
// Preconditions: finite points, stride >= 1.
// `known` (empty, or one entry per query): the queries whose entry is >= 0
// already hold their answer and are not searched again.
std::vector<double> TenthNeighbourSquaredDistances(std::span<const Vec3> points, size_t stride,
                                                   std::vector<double> known = {});

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_TENTH_NEIGHBOUR_H_
