// Shape operator of an implicit (paper eq. 8, algorithms.md §2.7).
#include "csrbf/principal_curvatures.h"

#include <cmath>

namespace csrbf {

Result<PrincipalCurvatures> CurvaturesFromJet(const Vec3& g, const std::array<double, 9>& h) {
  bool finite = std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z);
  for (double v : h) finite = finite && std::isfinite(v);
  if (!finite) {
    return Status(ErrorCode::kNumericalFailure, "curvature: non-finite gradient or Hessian");
  }
  const double len = Norm(g);
  if (!(len > 0)) return Status(ErrorCode::kNumericalFailure, "curvature: zero gradient");
  const Vec3 n = (1.0 / len) * g;
  // Branch-free orthonormal tangent pair (Duff et al. 2017): no cancellation
  // for any n, unlike crossing with a fixed axis.
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  const Vec3 t[2] = {{1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x},
                     {b, sign + n.y * n.y * a, -n.y}};
  // M = T^T H T / |g|: the shape operator in the tangent basis. Projecting
  // onto the tangent plane on both sides is exact because P^2 = P.
  double m[2][2];
  for (int r = 0; r < 2; ++r) {
    const Vec3 ht = {h[0] * t[r].x + h[1] * t[r].y + h[2] * t[r].z,
                     h[3] * t[r].x + h[4] * t[r].y + h[5] * t[r].z,
                     h[6] * t[r].x + h[7] * t[r].y + h[8] * t[r].z};
    for (int c = 0; c < 2; ++c) m[c][r] = Dot(t[c], ht) / len;
  }
  const double mean = 0.5 * (m[0][0] + m[1][1]);
  const double half_diff = 0.5 * (m[0][0] - m[1][1]);
  const double off = 0.5 * (m[0][1] + m[1][0]);  // symmetrize round-off
  const double disc = std::sqrt(half_diff * half_diff + off * off);
  return PrincipalCurvatures{mean + disc, mean - disc};
}

Result<PrincipalCurvatures> SurfaceCurvatures(const Implicit& f, const Vec3& x) {
  Vec3 g;
  Mat3 h;
  f.ValueGradientHessian(x, &g, &h);
  std::array<double, 9> flat;
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 3; ++c) flat[3 * r + c] = h[r][c];
  return CurvaturesFromJet(g, flat);
}

}  // namespace csrbf
