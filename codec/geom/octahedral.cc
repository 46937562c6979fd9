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

OctCell OctahedralQuantize(const Vec3& n, int bits) {
  const double l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
  if (!(l1 > 0) || !std::isfinite(l1)) {
    const uint32_t c = ((1u << bits) - 2) / 2;
    return {c, c};
  }
  double u = n.x / l1, v = n.y / l1;
  if (n.z < 0) {
    const double fu = (1 - std::fabs(v)) * (u < 0 ? -1 : 1);
    const double fv = (1 - std::fabs(u)) * (v < 0 ? -1 : 1);
    u = fu;
    v = fv;
  }
  const int64_t m = (int64_t{1} << bits) - 2;
  auto to_grid = [m](double a) {
    int64_t q = std::llround((a + 1) * 0.5 * static_cast<double>(m));
    return q < 0 ? 0 : (q > m ? m : q);
  };
  const int64_t s0 = to_grid(u), t0 = to_grid(v);
  // The rounded cell is not always the nearest by angle: try its neighbours.
  const Vec3 unit = geom::NormalizeVector(n);
  OctCell best{static_cast<uint32_t>(s0), static_cast<uint32_t>(t0)};
  double best_dot = Dot(unit, OctahedralDequantize(best, bits));
  for (int64_t ds = -1; ds <= 1; ++ds) {
    for (int64_t dt = -1; dt <= 1; ++dt) {
      const int64_t s = s0 + ds, t = t0 + dt;
      if ((ds == 0 && dt == 0) || s < 0 || t < 0 || s > m || t > m) continue;
      const OctCell c{static_cast<uint32_t>(s), static_cast<uint32_t>(t)};
      const double d = Dot(unit, OctahedralDequantize(c, bits));
      if (d > best_dot) {
        best_dot = d;
        best = c;
      }
    }
  }
  return best;
}

double OctahedralErrorBound(int bits) {
  return 3 * std::sqrt(2.0) / static_cast<double>((1u << bits) - 2);
}

}  // namespace csrbf
