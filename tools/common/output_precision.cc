#include "tools/common/output_precision.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace csrbf::tools {

bool NeedsFloat64(std::span<const Vec3> points, double resolution) {
  double largest = 0;
  for (const Vec3& p : points)
    largest = std::max({largest, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  if (largest == 0) return false;
  if (!(largest <= FLT_MAX) || !(resolution > 0)) return true;
  // largest = m 2^e with m in [0.5, 1): binary32 (24-bit significand) is
  // spaced 2^(e-24) there, and never finer than its subnormals, 2^-149.
  int e = 0;
  std::frexp(largest, &e);
  return std::max(std::ldexp(1.0, e - 24), std::ldexp(1.0, -149)) > 0.25 * resolution;
}

double PositionStep(const Header& header) {
  double step = 0;
  for (double extent : {header.bbox_extent.x, header.bbox_extent.y, header.bbox_extent.z}) {
    const double s = std::ldexp(extent, -int(header.position_bits));
    if (s > 0 && (step == 0 || s < step)) step = s;
  }
  return step;
}

}  // namespace csrbf::tools
