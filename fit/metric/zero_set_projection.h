// Moving points onto the zero set of a field (decoder side, module
// csrbf_metric; internal header). The contract is in exact_error.h (forward
// search (a)); the arithmetic is in zero_set_projection.cc.
#ifndef CSRBF_FIT_METRIC_ZERO_SET_PROJECTION_H_
#define CSRBF_FIT_METRIC_ZERO_SET_PROJECTION_H_

#include <cmath>
#include <optional>

#include "csrbf/exact_error.h"
#include "csrbf/vec3.h"

namespace csrbf::metric_internal {

struct ProjectionLimits {
  double reach = 1;         // the longest move along one line (> 0)
  double tolerance = 1e-13; // a step below this (length units) has converged
  int max_refinements = 16;  // accepted foot-point steps
};

inline bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A point of f = 0 with grad f there (or at a point within the tolerance).
struct SurfacePoint {
  Vec3 x;
  Vec3 gradient;
};

// The zero of f on the line through x along grad f(x), nearest x in the
// direction where |f| falls, or nothing: f undefined at x, grad f(x) = 0, no
// sign change or convergence within `reach` and kMaxLineEvaluations
// evaluations, or the line leaves the field's domain before the zero. f(x) = 0
// returns x.
std::optional<SurfacePoint> ProjectAlongGradient(const ScalarField& f, const Vec3& x,
                                                 const ProjectionLimits& limits);

// From `on_surface` (a point of f = 0), foot-point steps toward the point of
// f = 0 nearest p: move toward p's foot on the tangent plane there, project
// back onto f = 0, keep the result only when it is nearer to p (halving the
// move otherwise). Returns the nearest point reached: a local nearest point
// of the zero set unless the step budget ran out first.
SurfacePoint RefineFootPoint(const ScalarField& f, const Vec3& p, SurfacePoint on_surface,
                             const ProjectionLimits& limits);

}  // namespace csrbf::metric_internal

#endif  // CSRBF_FIT_METRIC_ZERO_SET_PROJECTION_H_
