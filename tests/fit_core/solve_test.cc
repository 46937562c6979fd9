#include "csrbf/csrbf_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "csrbf/point_queries.h"
#include "csrbf/psnr.h"
#include "tests/fit_core/shapes.h"

namespace csrbf {
namespace {

using testing::FibonacciSphere;
using testing::Oriented;

struct Fitted {
  std::vector<Vec3> centers;
  std::vector<double> targets, lambda;
  double sigma = 0, delta = 0;
  FitReport report;
};

// tolerance <= 0 keeps the FitOptions default.
Fitted Fit(const Oriented& s, Kernel k, SolverKind solver, double sigma_factor = 2.0,
           double tolerance = 0) {
  Fitted out;
  out.sigma = sigma_factor * MeanKthNeighborDistance(s.positions, 10);
  out.delta = DefaultDelta(s.positions, out.sigma);
  out.centers = BuildCenters(s.positions, s.normals, out.delta).value();
  out.targets = BuildTargets(s.positions.size(), out.delta).value();
  FitOptions opt;
  opt.kernel = k;
  opt.sigma = out.sigma;
  opt.solver = solver;
  if (tolerance > 0) opt.tolerance = tolerance;
  auto lambda = SolveCsrbf(out.centers, out.targets, opt, &out.report);
  EXPECT_TRUE(lambda.ok()) << lambda.status().ToString();
  if (lambda.ok()) out.lambda = *lambda;
  return out;
}

TEST(SolveTest, SphereFitInterpolatesEveryCenter) {
  const Oriented s = FibonacciSphere(1000, 1.0);
  for (Kernel k : {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6}) {
    Fitted fit = Fit(s, k, SolverKind::kLdlt);
    ASSERT_EQ(fit.lambda.size(), 2000u);
    EXPECT_EQ(fit.report.solver, "ldlt-amd");
    EXPECT_LT(fit.report.relative_residual, 1e-12);
    EXPECT_GT(fit.report.nnz, 2000u);
    auto f = Implicit::Create(k, fit.sigma, fit.centers, fit.lambda);
    ASSERT_TRUE(f.ok());
    double worst_on = 0, worst_off = 0;
    for (size_t j = 0; j < 1000; ++j) {
      worst_on = std::max(worst_on, std::fabs(f->Value(fit.centers[j])));
      worst_off = std::max(worst_off, std::fabs(f->Value(fit.centers[1000 + j]) - fit.delta));
    }
    EXPECT_LT(worst_on, 1e-10) << "kernel " << int(k);
    EXPECT_LT(worst_off, 1e-10) << "kernel " << int(k);
  }
}

TEST(SolveTest, SpherePsnrOnDenserSamplesAndOutwardGradient) {
  const Oriented s = FibonacciSphere(2000, 1.0);
  Fitted fit = Fit(s, Kernel::kC2, SolverKind::kAuto);
  std::vector<float> l32(fit.lambda.begin(), fit.lambda.end());
  auto f = Implicit::Create(Kernel::kC2, fit.sigma, fit.centers, l32);
  ASSERT_TRUE(f.ok());
  const Oriented dense = FibonacciSphere(10000, 1.0);  // none of these is a center
  QualityReport q = MeasureQuality(*f, dense.positions, BoundingBoxDiagonal(dense.positions));
  EXPECT_EQ(q.holes, 0u);
  EXPECT_EQ(q.evaluated, 10000u);
  EXPECT_GT(q.psnr_db, 60.0) << q.mean_taubin;
  // grad f points outward on the surface.
  for (size_t i = 0; i < dense.positions.size(); i += 97) {
    Vec3 g;
    f->ValueAndGradient(dense.positions[i], &g);
    EXPECT_GT(Dot(g, dense.normals[i]), 0.0);
  }
}

TEST(SolveTest, TorusAllSolversAgree) {
  const Oriented t = testing::Torus(90, 30, 1.0, 0.3);
  Fitted a = Fit(t, Kernel::kC2, SolverKind::kLdlt);
  Fitted b = Fit(t, Kernel::kC2, SolverKind::kCgIncompleteCholesky, 2.0, 1e-8);
  Fitted c = Fit(t, Kernel::kC2, SolverKind::kCgJacobi, 2.0, 1e-8);
  ASSERT_EQ(a.lambda.size(), b.lambda.size());
  ASSERT_EQ(a.lambda.size(), c.lambda.size());
  EXPECT_EQ(b.report.solver, "cg-ichol");
  EXPECT_EQ(c.report.solver, "cg-jacobi");
  EXPECT_GT(b.report.iterations, 0);
  EXPECT_LT(b.report.relative_residual, 1e-8);  // the tolerance asked for
  double scale = 0, diff_b = 0, diff_c = 0;
  for (size_t i = 0; i < a.lambda.size(); ++i) {
    scale = std::max(scale, std::fabs(a.lambda[i]));
    diff_b = std::max(diff_b, std::fabs(a.lambda[i] - b.lambda[i]));
    diff_c = std::max(diff_c, std::fabs(a.lambda[i] - c.lambda[i]));
  }
  EXPECT_LT(diff_b, 1e-6 * scale);
  EXPECT_LT(diff_c, 1e-6 * scale);
}

TEST(SolveTest, WarmStartNeedsFewerIterations) {
  const Oriented t = testing::Torus(60, 20, 1.0, 0.3);
  Fitted cold = Fit(t, Kernel::kC2, SolverKind::kCgJacobi);
  FitOptions opt;
  opt.sigma = cold.sigma;
  opt.solver = SolverKind::kCgJacobi;
  opt.initial_guess = cold.lambda;
  FitReport rep;
  auto warm = SolveCsrbf(cold.centers, cold.targets, opt, &rep);
  ASSERT_TRUE(warm.ok());
  EXPECT_LT(rep.iterations, cold.report.iterations / 2 + 1);
}

TEST(SolveTest, RefusesCoincidentCenters) {
  const Oriented s = FibonacciSphere(200, 1.0);
  std::vector<Vec3> c = BuildCenters(s.positions, s.normals, 0.01).value();
  std::vector<double> t = BuildTargets(200, 0.01).value();
  c[150] = c[17];
  FitOptions opt;
  opt.sigma = 0.5;
  for (SolverKind k : {SolverKind::kLdlt, SolverKind::kCgIncompleteCholesky}) {
    opt.solver = k;
    auto r = SolveCsrbf(c, t, opt, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("17 and 150"), std::string::npos) << r.status().message();
  }
}

TEST(SolveTest, RefusesNearlyCoincidentCenters) {
  const Oriented s = FibonacciSphere(200, 1.0);
  std::vector<Vec3> c = BuildCenters(s.positions, s.normals, 0.01).value();
  std::vector<double> t = BuildTargets(200, 0.01).value();
  c[150] = c[17] + Vec3{1e-13, 0, 0};
  FitOptions opt;
  opt.sigma = 0.5;
  for (SolverKind k : {SolverKind::kLdlt, SolverKind::kCgIncompleteCholesky,
                       SolverKind::kCgJacobi, SolverKind::kAuto}) {
    opt.solver = k;
    auto r = SolveCsrbf(c, t, opt, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kNumericalFailure) << r.status().ToString();
    EXPECT_NE(r.status().message().find("17 and 150"), std::string::npos) << r.status().message();
  }
  // 1e-6 sigma apart is still a (poorly conditioned) system, not refused by
  // the distance rule.
  c[150] = c[17] + Vec3{0.5e-6, 0, 0};
  opt.solver = SolverKind::kCgIncompleteCholesky;
  auto r = SolveCsrbf(c, t, opt, nullptr);
  if (!r.ok()) {
    EXPECT_EQ(r.status().message().find("1e-7 sigma"), std::string::npos);
  }
}

TEST(SolveTest, RejectsBadArguments) {
  std::vector<Vec3> c = {{0, 0, 0}, {1, 0, 0}};
  std::vector<double> t = {0, 1};
  FitOptions opt;
  EXPECT_EQ(SolveCsrbf(c, t, opt, nullptr).status().code(), ErrorCode::kInvalidArgument);
  opt.sigma = 1;
  EXPECT_EQ(SolveCsrbf(c, std::span<const double>(t.data(), 1), opt, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
  c[1].y = NAN;
  EXPECT_EQ(SolveCsrbf(c, t, opt, nullptr).status().code(), ErrorCode::kInvalidArgument);
  auto empty = SolveCsrbf({}, {}, opt, nullptr);
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST(OffSurfaceRuleTest, HalvingsOnAThinSlab) {
  // Two parallel planes 0.1 apart; outward normals face away from each other
  // except a few points whose normal points at the other sheet.
  std::vector<Vec3> p, n;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      p.push_back({i * 0.05, j * 0.05, 0.0});
      n.push_back({0, 0, -1});
      p.push_back({i * 0.05, j * 0.05, 0.1});
      n.push_back({0, 0, 1});
    }
  }
  n[0] = {0, 0, 1};  // points across the gap: needs halving
  EXPECT_NEAR(MeanNearestNeighborDistance(p), 0.05, 1e-12);
  EXPECT_NEAR(DefaultDelta(p, 1.0), 0.025, 1e-12);
  EXPECT_DOUBLE_EQ(DefaultDelta(p, 0.02), 0.01);
  std::vector<uint8_t> h = ChooseHalvings(p, n, 0.08);
  ASSERT_EQ(h.size(), p.size());
  // Offset 0.08 toward the sheet 0.1 away is nearer to it: halve once (0.04).
  EXPECT_EQ(h[0], 1);
  for (size_t i = 1; i < h.size(); ++i) EXPECT_EQ(h[i], 0) << i;
}

TEST(DedupTest, UniquePointIndices) {
  std::vector<Vec3> p = {{1, 2, 3}, {0, 0, 0}, {1, 2, 3}, {-0.0, 0, 0}, {5, 5, 5}};
  EXPECT_EQ(UniquePointIndices(p), (std::vector<uint32_t>{0, 1, 4}));
}

}  // namespace
}  // namespace csrbf
