// The "recommended support size" sigma_rec that both CSRBF supports are scaled
// from (Kitago & Gopi 2006 §3, §4: sigma = alpha * sigma_rec for subsampling,
// sigma = beta * sigma_rec for reconstruction; algorithms.md §3.4).
//
// Rule (a density proxy for OBS03's finest-level support, which the paper does
// not define):
//
//   sigma_rec = kSupportSizeFactor * mean over the points of the distance to
//               their kSupportSizeNeighbour-th nearest other point
//             = 4/3 * mean d_10.
//
// Why these constants: on a surface, a ball of radius d_10 holds about 11
// points, so a ball of radius 4/3 d_10 holds about 11 * 16/9 = 20 (the
// calibration target of algorithms.md §3.4 is a median N_i of 10 to 20 at
// alpha = 1; measured on the bunny: see subsample.h). And the paper's
// reconstruction factor beta = 1.5 then gives sigma_fit = 2 * mean d_10 of
// the subset, the support behind the reference PSNR figures of issue "fit".
//
// Module csrbf_neighbours (decoder side: csrbf-info reports the figure of a
// decoded file's points). Pure, thread-safe, scale-equivariant (scaling the
// points by s scales the result by s). At most kSupportSizeMaxQueries points
// (every ceil(n / 8192)-th, deterministic) are queried: the mean of 8192
// samples is within about 0.5% of the full mean on scans. The 10th
// neighbours are found exactly in a kd-tree (O(n log n)); the subsampler's
// grid search finds the same doubles (tests/fit_curvature/support_size_test.cc).
#ifndef CSRBF_SUPPORT_SIZE_H_
#define CSRBF_SUPPORT_SIZE_H_

#include <cstddef>
#include <span>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

inline constexpr int kSupportSizeNeighbour = 10;
inline constexpr double kSupportSizeFactor = 4.0 / 3.0;
inline constexpr size_t kSupportSizeMaxQueries = 1u << 13;

// sigma_rec of `points`, in their units. Duplicate points count as neighbours
// at distance 0 (so heavy duplication lowers the result).
// Errors: kInvalidArgument when there are fewer than kSupportSizeNeighbour + 1
// points, a coordinate is not finite, or the result is 0 (all points
// coincide in groups of more than kSupportSizeNeighbour).
Result<double> RecommendedSupportSize(std::span<const Vec3> points);

}  // namespace csrbf

#endif  // CSRBF_SUPPORT_SIZE_H_
