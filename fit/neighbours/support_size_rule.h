// Internal: RecommendedSupportSize's rule (support_size.h) over 10th-neighbour
// distances from any exact search, so that the subsampler can feed it its
// grid search (fit/subsample/tenth_neighbour.h, the same doubles as the
// kd-tree, found faster) and get the same sigma_rec bit for bit.
#ifndef CSRBF_FIT_NEIGHBOURS_SUPPORT_SIZE_RULE_H_
#define CSRBF_FIT_NEIGHBOURS_SUPPORT_SIZE_RULE_H_

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::support_internal {

// The squared 10th-neighbour distances of points 0, stride, 2 * stride, ...
// (KdTreeTenthNeighbourSquaredDistances' contract).
using TenthNeighbourSearch =
    std::function<std::vector<double>(std::span<const Vec3> points, size_t stride)>;

// RecommendedSupportSize(points) with `search` for its kd-tree: the same
// checks, errors and arithmetic.
Result<double> SupportSizeFrom(std::span<const Vec3> points, const TenthNeighbourSearch& search);

}  // namespace csrbf::support_internal

#endif  // CSRBF_FIT_NEIGHBOURS_SUPPORT_SIZE_RULE_H_
