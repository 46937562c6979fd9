// SolveCsrbfLeastSquares (csrbf_fit.h): a sparse set of centers on a torus,
// fitted by least squares to a dense sampling of the same torus, must give a
// zero set nearer the true torus than the interpolating fit of the centers
// alone (the distance to a torus is known in closed form).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "tests/fit_core/shapes.h"

namespace csrbf {
namespace {

constexpr double kMajor = 1.0, kMinor = 0.4;

double TorusDistance(const Vec3& p) {
  const double ring = std::sqrt(p.x * p.x + p.y * p.y) - kMajor;
  return std::fabs(std::sqrt(ring * ring + p.z * p.z) - kMinor);
}

struct Problem {
  testing::Oriented centers_on, data;
  std::vector<Vec3> centers;
  std::vector<double> targets;
  FitOptions fit;
};

// data_u x data_v data points (the default 6,000; above 8,192 data rows the
// products run on two threads when asked).
Problem MakeProblem(int data_u = 120, int data_v = 50) {
  Problem p;
  p.centers_on = testing::Torus(24, 10, kMajor, kMinor, 7);
  p.data = testing::Torus(data_u, data_v, kMajor, kMinor, 8);
  p.fit.kernel = Kernel::kC2;
  p.fit.sigma = 2.0 * MeanKthNeighborDistance(p.centers_on.positions, 10);
  p.fit.solver = SolverKind::kLdlt;
  const double delta = DefaultDelta(p.centers_on.positions, p.fit.sigma);
  p.centers = BuildCenters(p.centers_on.positions, p.centers_on.normals, delta).value();
  p.targets = BuildTargets(p.centers_on.positions.size(), delta).value();
  return p;
}

// Mean distance to the true torus of the data points moved onto f = 0 by
// Newton steps along the gradient, and the mean f^2 at the data points.
struct Errors {
  double zero_set = 0, squared_value = 0;
};

Errors Measure(const Problem& p, const std::vector<double>& lambda) {
  auto f = Implicit::Create(p.fit.kernel, p.fit.sigma, p.centers, lambda);
  EXPECT_TRUE(f.ok());
  Errors e;
  for (const Vec3& x0 : p.data.positions) {
    Vec3 g;
    const double v0 = f->ValueAndGradient(x0, &g);
    e.squared_value += v0 * v0;
    Vec3 x = x0;
    for (int step = 0; step < 8; ++step) {
      const double v = f->ValueAndGradient(x, &g);
      const double g2 = g.x * g.x + g.y * g.y + g.z * g.z;
      if (!(g2 > 0)) break;
      x = x - (v / g2) * g;
    }
    e.zero_set += TorusDistance(x);
  }
  e.zero_set /= double(p.data.positions.size());
  e.squared_value /= double(p.data.positions.size());
  return e;
}

TEST(LeastSquaresFit, ZeroSetFollowsTheDenseDataBetterThanInterpolation) {
  const Problem p = MakeProblem();
  const std::vector<double> interpolated = SolveCsrbf(p.centers, p.targets, p.fit, nullptr).value();
  FitReport rep;
  auto ls = SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit,
                                   LeastSquaresOptions(), interpolated, &rep);
  ASSERT_TRUE(ls.ok()) << ls.status().ToString();
  EXPECT_EQ(rep.solver, "least-squares-cg-ichol");
  EXPECT_GT(rep.iterations, 0);
  EXPECT_LE(rep.iterations, LeastSquaresOptions().max_iterations);
  const Errors before = Measure(p, interpolated), after = Measure(p, *ls);
  // Both figures fall by a wide margin, not by rounding.
  EXPECT_LT(after.squared_value, 0.5 * before.squared_value);
  EXPECT_LT(after.zero_set, 0.8 * before.zero_set)
      << "interpolation " << before.zero_set << ", least squares " << after.zero_set;
}

// The least-squares objective |A lambda - b|^2: f^2 at the data points plus
// the center rows' squared misfit at the default weight.
double Objective(const Problem& p, const std::vector<double>& lambda) {
  auto f = Implicit::Create(p.fit.kernel, p.fit.sigma, p.centers, lambda).value();
  double sum = 0;
  for (const Vec3& x : p.data.positions) sum += f.Value(x) * f.Value(x);
  for (size_t j = 0; j < p.centers.size(); ++j) {
    const double d = f.Value(p.centers[j]) - p.targets[j];
    sum += LeastSquaresOptions().center_weight * d * d;
  }
  return sum;
}

TEST(LeastSquaresFit, TenPreconditionedStepsReachTheConvergedObjective) {
  // The preconditioner (IC(0) of Phi, applied twice) is what makes a few
  // steps enough (least_squares.cc): 10 steps from the interpolating fit
  // close all but 2% of the gap to a fully converged solve.
  const Problem p = MakeProblem();
  const std::vector<double> start = SolveCsrbf(p.centers, p.targets, p.fit, nullptr).value();
  LeastSquaresOptions few, converged;
  few.max_iterations = 10;
  converged.max_iterations = 2000;
  converged.tolerance = 1e-12;
  FitReport rep;
  const double e_start = Objective(p, start);
  const double e_few = Objective(
      p, SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit, few, start, &rep)
             .value());
  EXPECT_EQ(rep.iterations, 10);
  const double e_converged =
      Objective(p, SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit,
                                          converged, start, &rep)
                       .value());
  EXPECT_GT(rep.iterations, 10);
  ASSERT_LT(e_converged, 0.7 * e_start);  // measured 0.51: a real gap to close
  EXPECT_LE(e_few - e_converged, 0.02 * (e_start - e_converged))
      << "start " << e_start << ", 10 steps " << e_few << ", converged " << e_converged;
}

TEST(LeastSquaresFit, AHeavyCenterWeightKeepsTheInterpolation) {
  // w large: the center rows dominate, so f stays near the targets there.
  const Problem p = MakeProblem();
  const std::vector<double> interpolated = SolveCsrbf(p.centers, p.targets, p.fit, nullptr).value();
  LeastSquaresOptions heavy, light;
  heavy.center_weight = 1e4;
  light.center_weight = 1e-2;
  auto worst = [&](const std::vector<double>& lambda) {
    auto f = Implicit::Create(p.fit.kernel, p.fit.sigma, p.centers, lambda).value();
    double w = 0;
    for (size_t j = 0; j < p.centers.size(); ++j)
      w = std::max(w, std::fabs(f.Value(p.centers[j]) - p.targets[j]));
    return w;
  };
  const double w_heavy = worst(SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions,
                                                      p.fit, heavy, interpolated, nullptr)
                                   .value());
  const double w_light = worst(SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions,
                                                      p.fit, light, interpolated, nullptr)
                                   .value());
  EXPECT_LT(w_heavy, 0.2 * w_light) << w_heavy << " vs " << w_light;
}

TEST(LeastSquaresFit, SameInputsGiveTheSameCoefficients) {
  const Problem p = MakeProblem();
  const std::vector<double> start = SolveCsrbf(p.centers, p.targets, p.fit, nullptr).value();
  auto a = SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit, {}, start, nullptr);
  auto b = SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit, {}, start, nullptr);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
}

TEST(LeastSquaresFit, TheThreadCountDoesNotChangeTheCoefficients) {
  Problem p = MakeProblem(200, 60);  // 12,000 data rows: two threads take part
  const std::vector<double> start = SolveCsrbf(p.centers, p.targets, p.fit, nullptr).value();
  FitReport one_rep, two_rep;
  p.fit.threads = 1;
  auto one = SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit, {}, start,
                                    &one_rep);
  p.fit.threads = 2;
  auto two = SolveCsrbfLeastSquares(p.centers, p.targets, p.data.positions, p.fit, {}, start,
                                    &two_rep);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one_rep.threads, 1);
  EXPECT_EQ(two_rep.threads, 2);
  EXPECT_EQ(*one, *two);  // bit for bit
}

TEST(LeastSquaresFit, RejectsBadArguments) {
  const Problem p = MakeProblem();
  auto call = [&](std::span<const Vec3> centers, std::span<const double> targets,
                  std::span<const Vec3> data, FitOptions fit, LeastSquaresOptions ls,
                  std::span<const double> initial) {
    return SolveCsrbfLeastSquares(centers, targets, data, fit, ls, initial, nullptr).status().code();
  };
  const LeastSquaresOptions ok;
  EXPECT_EQ(call(p.centers, std::span(p.targets).first(3), p.data.positions, p.fit, ok, {}),
            ErrorCode::kInvalidArgument);
  const std::vector<double> short_initial(5, 0.0);
  EXPECT_EQ(call(p.centers, p.targets, p.data.positions, p.fit, ok, short_initial),
            ErrorCode::kInvalidArgument);
  std::vector<Vec3> bad_data = p.data.positions;
  bad_data[17].y = std::nan("");
  EXPECT_EQ(call(p.centers, p.targets, bad_data, p.fit, ok, {}), ErrorCode::kInvalidArgument);
  FitOptions no_sigma = p.fit;
  no_sigma.sigma = 0;
  EXPECT_EQ(call(p.centers, p.targets, p.data.positions, no_sigma, ok, {}),
            ErrorCode::kInvalidArgument);
  LeastSquaresOptions zero_weight, no_steps;
  zero_weight.center_weight = 0;
  no_steps.max_iterations = 0;
  EXPECT_EQ(call(p.centers, p.targets, p.data.positions, p.fit, zero_weight, {}),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(call(p.centers, p.targets, p.data.positions, p.fit, no_steps, {}),
            ErrorCode::kInvalidArgument);
  // No data points at all is the interpolation problem in least squares.
  EXPECT_EQ(call(p.centers, p.targets, {}, p.fit, ok, {}), ErrorCode::kOk);
}

}  // namespace
}  // namespace csrbf
