// spec §9.1: the octahedral quantizer (encoder side; its exactly specified
// inverse is in codec/geom/octahedral.cc).
#include <cmath>

#include "codec/geom/normal_math.h"
#include "csrbf/normal_coder.h"

namespace csrbf {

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

}  // namespace csrbf
