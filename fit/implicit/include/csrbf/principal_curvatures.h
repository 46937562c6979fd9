// Principal curvatures of an implicit surface (paper §3.3, eq. 8): from the
// gradient and Hessian of any implicit, and of the decoded CSRBF function.
// Decoder side (module csrbf_implicit): applications measure the curvature of
// what they decoded with no fitting code.
#ifndef CSRBF_PRINCIPAL_CURVATURES_H_
#define CSRBF_PRINCIPAL_CURVATURES_H_

#include <array>

#include "csrbf/implicit.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Signed principal curvatures, k1 >= k2, in 1/length of the input. The sign
// follows the implicit's gradient: with f increasing outward (MPU's convention)
// a convex region has k1, k2 > 0. A sphere of radius R gives (1/R, 1/R).
struct PrincipalCurvatures {
  double k1 = 0;
  double k2 = 0;
};

// max(|k1|, |k2|): the curvature term of eq. 9 before epsilon is added.
inline double MaxAbsCurvature(const PrincipalCurvatures& k) {
  const double a = k.k1 < 0 ? -k.k1 : k.k1;
  const double b = k.k2 < 0 ? -k.k2 : k.k2;
  return a > b ? a : b;
}

// Value, gradient and Hessian of an implicit at one point. The Hessian is
// symmetric, stored row-major: hessian[3 * r + c] = d2f / dx_r dx_c.
struct ImplicitJet {
  double value = 0;
  Vec3 gradient;
  std::array<double, 9> hessian{};
};

// Principal curvatures of the level set of f through x from g = grad f(x) and
// H = Hessian f(x) (algorithms.md §2.7): the eigenvalues of the shape operator
// P H / |g| restricted to the tangent plane, P = I - n n^T, n = g / |g|.
// Works for any implicit whose jet is known; no unit assumption.
// Errors: kNumericalFailure if |g| is zero or any input is not finite.
Result<PrincipalCurvatures> CurvaturesFromJet(const Vec3& gradient,
                                              const std::array<double, 9>& hessian);

// The principal curvatures of the level set of the decoded f through x
// (its zero set when x is on the surface), from f's analytic gradient and
// Hessian. Errors as CurvaturesFromJet (e.g. no center within sigma of x).
Result<PrincipalCurvatures> SurfaceCurvatures(const Implicit& f, const Vec3& x);

}  // namespace csrbf

#endif  // CSRBF_PRINCIPAL_CURVATURES_H_
