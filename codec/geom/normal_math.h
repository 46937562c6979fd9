// Exactly specified vector arithmetic of the normal decoder (spec §9.1, §9.4).
// Every operation is one IEEE binary64 operation in the order written; the
// build forbids FMA contraction, so encoder and decoder agree bit for bit.
#ifndef CSRBF_CODEC_GEOM_NORMAL_MATH_H_
#define CSRBF_CODEC_GEOM_NORMAL_MATH_H_

#include <cstdint>

#include "csrbf/vec3.h"

namespace csrbf::geom {

// (x, y, z) / sqrt(x^2 + y^2 + z^2), squared length summed exactly in int64.
// Precondition: not all zero, |x|, |y|, |z| < 2^26.
Vec3 NormalizeIntegerVector(int64_t x, int64_t y, int64_t z);
// v / sqrt((v.x*v.x + v.y*v.y) + v.z*v.z). Precondition: v nonzero and finite.
Vec3 NormalizeVector(const Vec3& v);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_NORMAL_MATH_H_
