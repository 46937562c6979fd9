#include "csrbf/normalize.h"

#include <algorithm>

namespace csrbf {

NormalizeTransform ComputeNormalization(std::span<const Vec3> points) {
  NormalizeTransform t;
  if (points.empty()) return t;
  const auto [lo, hi] = BoundingBox(points);
  t.origin = lo;
  const double diag = Norm(hi - lo);
  t.scale = diag > 0 ? 1.0 / diag : 1.0;
  return t;
}

std::vector<Vec3> ApplyNormalization(const NormalizeTransform& t, std::span<const Vec3> points) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(t.Apply(p));
  return out;
}

}  // namespace csrbf
