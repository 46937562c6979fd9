// The CG path (fit/solve/pcg.h): bit-identical results for any thread count,
// agreement with LDL^T at the default tolerance, and the PSNR the default
// tolerance was chosen by (csrbf_fit.h: FitOptions::tolerance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"
#include "csrbf/psnr.h"
#include "tests/fit_core/shapes.h"
#include "tests/fit_core/shuffled_bunny.h"

namespace csrbf {
namespace {

struct Problem {
  std::vector<Vec3> centers;
  std::vector<double> targets;
  double sigma = 0;
};

Problem Make(const std::vector<Vec3>& p, const std::vector<Vec3>& n) {
  Problem pr;
  pr.sigma = 2.0 * MeanKthNeighborDistance(p, 10);
  const double delta = 0.5 * MeanNearestNeighborDistance(p);
  pr.centers = BuildCenters(p, n, delta).value();
  pr.targets = BuildTargets(p.size(), delta).value();
  return pr;
}

std::vector<double> Solve(const Problem& pr, SolverKind kind, int threads, double tolerance,
                          FitReport* rep) {
  FitOptions opt;
  opt.sigma = pr.sigma;
  opt.solver = kind;
  opt.threads = threads;
  if (tolerance > 0) opt.tolerance = tolerance;
  auto r = SolveCsrbf(pr.centers, pr.targets, opt, rep);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : std::vector<double>{};
}

bool BitIdentical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SolvePcgTest, BitIdenticalForAnyThreadCount) {
  // 24,000 centers: several row blocks per thread, so the split matters.
  const testing::Oriented t = testing::Torus(200, 60, 1.0, 0.3);
  const Problem pr = Make(t.positions, t.normals);
  ASSERT_GT(pr.centers.size(), 20000u);
  for (SolverKind kind : {SolverKind::kCgIncompleteCholesky, SolverKind::kCgJacobi}) {
    FitReport r1, r2, r3;
    const std::vector<double> one = Solve(pr, kind, 1, 0, &r1);
    const std::vector<double> two = Solve(pr, kind, 2, 0, &r2);
    // Jacobi needs many more iterations: two thread counts suffice for it.
    const std::vector<double> three =
        kind == SolverKind::kCgJacobi ? one : Solve(pr, kind, 3, 0, &r3);
    if (kind == SolverKind::kCgJacobi) r3 = r1;
    ASSERT_EQ(one.size(), pr.centers.size());
    EXPECT_TRUE(BitIdentical(one, two)) << r1.solver;
    EXPECT_TRUE(BitIdentical(one, three)) << r1.solver;
    EXPECT_EQ(r1.iterations, r2.iterations);
    EXPECT_EQ(r1.nnz, r3.nnz);
    EXPECT_EQ(r1.relative_residual, r3.relative_residual);
    EXPECT_LE(r1.relative_residual, 1e-4 * 1.01);  // the default tolerance (recurrence vs true)
  }
}

TEST(SolvePcgTest, DefaultToleranceAgreesWithLdltOnASphere) {
  const testing::Oriented s = testing::FibonacciSphere(3000, 1.0);
  const Problem pr = Make(s.positions, s.normals);
  FitReport rl, rc;
  const std::vector<double> exact = Solve(pr, SolverKind::kLdlt, 1, 0, &rl);
  const std::vector<double> cg = Solve(pr, SolverKind::kCgIncompleteCholesky, 2, 0, &rc);
  ASSERT_EQ(exact.size(), cg.size());
  EXPECT_EQ(rc.solver, "cg-ichol");
  EXPECT_GT(rc.iterations, 0);
  EXPECT_LT(rc.relative_residual, 1e-4 * 1.01);
  // The fitted functions agree on the surface to far below the off-surface
  // distance delta (the figure the residual is relative to).
  auto fe = Implicit::Create(Kernel::kC2, pr.sigma, pr.centers, exact).value();
  auto fc = Implicit::Create(Kernel::kC2, pr.sigma, pr.centers, cg).value();
  const testing::Oriented dense = testing::FibonacciSphere(5000, 1.0);
  const double delta = pr.targets[3000];
  double worst = 0;
  for (const Vec3& x : dense.positions) worst = std::max(worst, std::fabs(fe.Value(x) - fc.Value(x)));
  EXPECT_LT(worst, 1e-2 * delta);
  const double peak = BoundingBoxDiagonal(dense.positions);
  const QualityReport qe = MeasureQuality(fe, dense.positions, peak);
  const QualityReport qc = MeasureQuality(fc, dense.positions, peak);
  // At ~88 dB (far above any scan's) the 1e-4 residual shows as a few
  // hundredths of a dB either way; the 0.01 dB criterion is the bunny's below.
  EXPECT_GT(qe.psnr_db, 80.0);
  EXPECT_NEAR(qc.psnr_db, qe.psnr_db, 0.1);
}

TEST(SolvePcgTest, BunnyDefaultToleranceKeepsPsnr) {
  // The measurement behind FitOptions::tolerance = 1e-4: float32 lambda, PSNR
  // within 0.01 dB of a 1e-8 solve at 5,000 and 20,000 points (40,000 centers).
  std::string error;
  const auto bunny = testing::LoadShuffledBunny(&error);
  ASSERT_TRUE(error.empty()) << error;
  if (!bunny) GTEST_SKIP() << "bunny.ply absent";
  const PointCloud* cloud = &bunny->cloud;
  const std::vector<Vec3>& all = cloud->positions;
  const double peak = bunny->peak;
  const std::vector<uint32_t>& perm = bunny->perm;
  for (size_t n : {size_t{5000}, size_t{20000}}) {
    std::vector<Vec3> p, nn;
    for (size_t k = 0; k < n; ++k) {
      p.push_back(all[perm[k]]);
      nn.push_back(cloud->normals[perm[k]]);
    }
    const Problem pr = Make(p, nn);
    double psnr[2];
    int iterations[2];
    for (int v = 0; v < 2; ++v) {
      FitReport rep;
      const std::vector<double> l =
          Solve(pr, SolverKind::kCgIncompleteCholesky, 0, v == 0 ? 0 : 1e-8, &rep);
      ASSERT_EQ(l.size(), pr.centers.size());
      std::vector<float> l32(l.begin(), l.end());
      auto f = Implicit::Create(Kernel::kC2, pr.sigma, pr.centers, l32).value();
      psnr[v] = MeasureQuality(f, all, peak, {}, 2).psnr_db;
      iterations[v] = rep.iterations;
    }
    EXPECT_NEAR(psnr[0], psnr[1], 0.01) << "N=" << n;
    EXPECT_LT(iterations[0], iterations[1]) << "N=" << n;
  }
}

}  // namespace
}  // namespace csrbf
