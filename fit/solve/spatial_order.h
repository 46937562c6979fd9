// Internal: a spatial ordering of the centers for incomplete Cholesky with
// the natural ordering (pcg.h), shared by the interpolating and the
// least-squares solve.
#ifndef CSRBF_FIT_SOLVE_SPATIAL_ORDER_H_
#define CSRBF_FIT_SOLVE_SPATIAL_ORDER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf {

// The center indices in Morton (Z-order) of sigma-sized cells: neighbours in
// space get nearby indices, which is what lets IC(0) with the natural
// ordering work well (and costs far less than an AMD ordering of the whole
// matrix). order[k] is the center placed at index k.
std::vector<uint32_t> SpatialOrder(std::span<const Vec3> centers, double sigma);

}  // namespace csrbf

#endif  // CSRBF_FIT_SOLVE_SPATIAL_ORDER_H_
