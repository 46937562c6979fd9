// spec §9.1: the octahedral map and its exactly specified inverse.
#include <cmath>

#include "codec/geom/normal_math.h"
#include "csrbf/normal_coder.h"

namespace csrbf {
namespace geom {

Vec3 NormalizeIntegerVector(int64_t x, int64_t y, int64_t z) {
  // spec §9.1: the squared length is exact in int64 and below 2^53, so its
  // conversion is exact; one sqrt and three divisions, all correctly rounded.
  const int64_t l2 = x * x + y * y + z * z;
  const double len = std::sqrt(static_cast<double>(l2));
  return {static_cast<double>(x) / len, static_cast<double>(y) / len,
          static_cast<double>(z) / len};
}

Vec3 NormalizeVector(const Vec3& v) {
  const double len = std::sqrt((v.x * v.x + v.y * v.y) + v.z * v.z);
  return {v.x / len, v.y / len, v.z / len};
}

}  // namespace geom

Vec3 OctahedralDequantize(const OctCell& c, int bits) {
  const int64_t m = (int64_t{1} << bits) - 2;
  const int64_t u = 2 * int64_t{c.s} - m, w = 2 * int64_t{c.t} - m;
  const int64_t au = u < 0 ? -u : u, aw = w < 0 ? -w : w;
  const int64_t z = m - au - aw;
  int64_t x = u, y = w;
  if (z < 0) {  // lower hemisphere: unfold the corner triangles
    x = (u < 0 ? -1 : 1) * (m - aw);
    y = (w < 0 ? -1 : 1) * (m - au);
  }
  return geom::NormalizeIntegerVector(x, y, z);
}

double OctahedralErrorBound(int bits) {
  return 3 * std::sqrt(2.0) / static_cast<double>((1u << bits) - 2);
}

}  // namespace csrbf
