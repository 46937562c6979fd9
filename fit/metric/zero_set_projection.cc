// Safeguarded root finding along a line, and foot-point refinement.
//
// Along the line x + t n (n the unit gradient at x), h(t) = f(x + t n) has
// h'(0) = |grad f(x)| > 0, so the zero nearest x in the direction where |f|
// falls lies at t of sign s = -sign(h(0)). Two phases:
//  1. Search: Newton steps from the last point; when Newton does not move on
//     in direction s (h' of the wrong sign, a flat spot), the step doubles
//     instead. A trial where f is undefined is pulled halfway back, at most
//     kRetreats times, then the search fails: the projection never passes
//     through a point outside the field's domain. Newton converging from one
//     side without a sign change (a convex h) ends here too.
//  2. Bracketed: with h(a) and h(b) of opposite signs, Newton from the end of
//     smaller |h|, replaced by bisection whenever the Newton point leaves
//     (a, b) or the step fails to halve the one before (so the bracket
//     shrinks geometrically whatever f does).
// Both phases stop at a step below `tolerance`, and together use at most
// kMaxLineEvaluations evaluations.
//
// Foot-point steps (RefineFootPoint): from x on f = 0 with unit normal n,
// the tangential part of p - x points to p's foot on the tangent plane; a
// share of it is taken and the point projected back onto f = 0. At the
// nearest point the tangential part vanishes (p - x is along the normal).
#include "fit/metric/zero_set_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace csrbf::metric_internal {
namespace {

constexpr int kRetreats = 4;
// Foot-point steps: the full tangent-plane step converges at the rate
// d * kappa (distance times curvature) and diverges past 1 (a point far
// outside a strongly curved part). So the residual the full step leaves is
// measured (free: the projection returns the gradient there) and, unless it
// is small, a secant share of the step is tried as well, halved up to
// kFootHalvings times while nothing comes nearer. kFootTolerance: a
// remaining tangential offset below this share of the distance changes the
// distance by < 1e-12 of itself (the error is second order in it).
constexpr int kFootHalvings = 5;
constexpr double kFootTolerance = 1e-6;
// A full step that leaves under this share of the tangential offset is kept
// as it is (the usual case near a scan: d * kappa ~ 0.01); the secant share
// is clamped to [kMinShare, kMaxShare].
constexpr double kSecantSkip = 0.05;
constexpr double kMinShare = 1.0 / 64, kMaxShare = 4.0;

struct LineSample {
  double t = 0, h = 0, dh = 0;
  Vec3 gradient;
};

class Line {
 public:
  Line(const ScalarField& f, const Vec3& x, const Vec3& n) : f_(f), x_(x), n_(n) {}
  // False where f is undefined or not finite.
  bool Eval(double t, LineSample* s) {
    ++evaluations_;
    double v = 0;
    Vec3 g;
    if (!f_(At(t), &v, &g) || !std::isfinite(v) || !Finite(g)) return false;
    *s = {t, v, Dot(g, n_), g};
    return true;
  }
  Vec3 At(double t) const { return x_ + t * n_; }
  SurfacePoint Point(const LineSample& s) const { return {At(s.t), s.gradient}; }
  int evaluations() const { return evaluations_; }

 private:
  const ScalarField& f_;
  Vec3 x_, n_;
  int evaluations_ = 0;
};

bool SameSign(double a, double b) { return (a > 0) == (b > 0); }

}  // namespace

std::optional<SurfacePoint> ProjectAlongGradient(const ScalarField& f, const Vec3& x,
                                                 const ProjectionLimits& limits) {
  double v = 0;
  Vec3 g;
  if (!f(x, &v, &g) || !std::isfinite(v) || !Finite(g)) return std::nullopt;
  if (v == 0) return SurfacePoint{x, g};
  const double gn = Norm(g);
  if (!(gn > 0) || !std::isfinite(gn)) return std::nullopt;
  Line line(f, x, (1.0 / gn) * g);
  const double s = v > 0 ? -1.0 : 1.0;
  const double tol = limits.tolerance;

  // Phase 1: search for a sign change (or one-sided Newton convergence).
  LineSample cur{0, v, gn, g};
  LineSample far;
  double step = std::fabs(v) / gn;
  for (;;) {
    if (line.evaluations() >= kMaxLineEvaluations) return std::nullopt;
    const double newton = cur.t - cur.h / cur.dh;
    double next = (std::isfinite(newton) && (newton - cur.t) * s > 0)
                      ? newton
                      : cur.t + s * std::max(step, std::fabs(cur.t));
    if (std::fabs(next - cur.t) <= tol) return line.Point(cur);
    if (std::fabs(next) > limits.reach) {
      next = s * limits.reach;
      if (next == cur.t) return std::nullopt;
    }
    LineSample trial;
    bool ok = line.Eval(next, &trial);
    for (int r = 0; !ok && r < kRetreats; ++r) {
      next = 0.5 * (cur.t + next);
      ok = line.Eval(next, &trial);
    }
    if (!ok) return std::nullopt;
    if (trial.h == 0) return line.Point(trial);
    if (!SameSign(trial.h, v)) {
      far = trial;
      break;
    }
    step = std::fabs(trial.t - cur.t);
    cur = trial;
  }

  // Phase 2: [cur, far] brackets the zero.
  LineSample lo = cur, hi = far;  // h(lo) has v's sign, h(hi) the other
  double last_step = std::fabs(hi.t - lo.t);
  while (line.evaluations() < kMaxLineEvaluations) {
    const LineSample& best = std::fabs(lo.h) <= std::fabs(hi.h) ? lo : hi;
    const double a = std::min(lo.t, hi.t), b = std::max(lo.t, hi.t);
    double next = best.t - best.h / best.dh;
    if (!(next > a && next < b) || !(std::fabs(next - best.t) <= 0.5 * last_step)) {
      next = 0.5 * (a + b);
    }
    last_step = std::fabs(next - best.t);
    // Converged: the zero is within tol of `next`; the gradient of the
    // sample beside it stands for the gradient there.
    if (last_step <= tol || b - a <= tol) return SurfacePoint{line.At(next), best.gradient};
    LineSample trial;
    if (!line.Eval(next, &trial)) return std::nullopt;
    if (trial.h == 0) return line.Point(trial);
    (SameSign(trial.h, v) ? lo : hi) = trial;
  }
  // Out of evaluations: the bracket end nearer the zero (|h| smaller).
  return line.Point(std::fabs(lo.h) <= std::fabs(hi.h) ? lo : hi);
}

namespace {

// The tangential part of p - x at a surface point: toward p's foot on the
// tangent plane there. False where the gradient vanishes.
bool TowardFoot(const Vec3& p, const SurfacePoint& x, Vec3* along) {
  const double gn = Norm(x.gradient);
  if (!(gn > 0) || !std::isfinite(gn)) return false;
  const Vec3 n = (1.0 / gn) * x.gradient;
  *along = (p - x.x) - Dot(p - x.x, n) * n;
  return true;
}

}  // namespace

SurfacePoint RefineFootPoint(const ScalarField& f, const Vec3& p, SurfacePoint x,
                             const ProjectionLimits& limits) {
  double best = SquaredDistance(p, x.x);
  Vec3 along;
  for (int k = 0; k < limits.max_refinements && TowardFoot(p, x, &along); ++k) {
    const double len2 = Dot(along, along);
    // Converged: p - x is along the normal.
    if (std::sqrt(len2) <= std::max(limits.tolerance, kFootTolerance * std::sqrt(best))) break;
    auto attempt = [&](double share, SurfacePoint* y) {
      const std::optional<SurfacePoint> r = ProjectAlongGradient(f, x.x + share * along, limits);
      if (r) *y = *r;
      return r ? SquaredDistance(p, r->x) : std::numeric_limits<double>::infinity();
    };
    SurfacePoint y;
    double d = attempt(1.0, &y);
    // The full step leaves the residual rho * along (rho = 1 - (1 + d kappa)
    // along this direction); unless that is small, the secant share
    // 1 / (1 - rho) removes it to first order.
    Vec3 after;
    double share = 0.5;
    if (d < std::numeric_limits<double>::infinity() && TowardFoot(p, y, &after)) {
      const double rho = Dot(after, along) / len2;
      if (std::fabs(rho) <= kSecantSkip) share = 0;
      else if (rho < 1) share = std::clamp(1.0 / (1.0 - rho), kMinShare, kMaxShare);
    }
    for (int h = 0; share > 0 && h < kFootHalvings; ++h, share *= 0.5) {
      SurfacePoint z;
      const double dz = attempt(share, &z);
      if (dz < d) {
        d = dz;
        y = z;
      }
      if (d < best) break;
    }
    if (!(d < best)) break;
    best = d;
    x = y;
  }
  return x;
}

}  // namespace csrbf::metric_internal
