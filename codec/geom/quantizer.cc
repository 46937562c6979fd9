// spec §5.2: dequantization on the position grid; spec §8.1: Morton order.
#include <cmath>

#include "csrbf/position_coder.h"

namespace csrbf {
namespace {

double DequantizeAxis(uint32_t q, double lo, double extent, int bits) {
  const double step = std::ldexp(extent, -bits);  // exact
  const double t = static_cast<double>(q) + 0.5;  // exact
  const double u = t * step;                      // one rounding
  return lo + u;                                  // one rounding
}

// True when the most significant set bit of a is below that of b.
bool LessMsb(uint32_t a, uint32_t b) { return a < b && a < (a ^ b); }

}  // namespace

Vec3 DequantizePosition(const Cell& c, const QuantizationGrid& g) {
  return {DequantizeAxis(c.x, g.bbox_min.x, g.bbox_extent.x, g.bits),
          DequantizeAxis(c.y, g.bbox_min.y, g.bbox_extent.y, g.bits),
          DequantizeAxis(c.z, g.bbox_min.z, g.bbox_extent.z, g.bits)};
}

bool MortonLess(const Cell& a, const Cell& b) {
  // The axis whose differing bit is most significant decides; at equal bit
  // positions x outranks y outranks z.
  const uint32_t dx = a.x ^ b.x, dy = a.y ^ b.y, dz = a.z ^ b.z;
  int axis = 0;
  uint32_t best = dx;
  if (LessMsb(best, dy)) { axis = 1; best = dy; }
  if (LessMsb(best, dz)) { axis = 2; best = dz; }
  if (best == 0) return false;
  return axis == 0 ? a.x < b.x : (axis == 1 ? a.y < b.y : a.z < b.z);
}

}  // namespace csrbf
