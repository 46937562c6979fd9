// The IC(0) preconditioner of fit/solve/pcg.h on its own: an SPD operator
// (symmetric, positive), the shift doubling after breakdowns, and the
// symmetric product against Eigen's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/offsurface.h"
#include "fit/solve/assemble.h"
#include "fit/solve/pcg.h"
#include "tests/fit_core/shapes.h"

namespace csrbf {
namespace {

CsrbfMatrix TorusMatrix(double sigma_factor) {
  const testing::Oriented t = testing::Torus(80, 25, 1.0, 0.3);
  const double sigma = sigma_factor * MeanKthNeighborDistance(t.positions, 10);
  const double delta = 0.5 * MeanNearestNeighborDistance(t.positions);
  const std::vector<Vec3> c = BuildCenters(t.positions, t.normals, delta).value();
  CsrbfMatrix a;
  EXPECT_TRUE(AssembleCsrbfMatrix(c, Kernel::kC2, sigma, false, &a).ok());
  return a;
}

TEST(SolveIcTest, PreconditionerIsSymmetricPositiveAndShiftDoubles) {
  const CsrbfMatrix a = TorusMatrix(2.0);
  const size_t n = static_cast<size_t>(a.cols());
  IncompleteCholeskyPreconditioner ic;
  const double first = 1e-9;
  ASSERT_TRUE(ic.Compute(a, first).ok());
  EXPECT_GE(ic.shift(), first);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::vector<double> r1(n), r2(n), z1(n), z2(n);
  for (size_t i = 0; i < n; ++i) {
    r1[i] = g(rng);
    r2[i] = g(rng);
  }
  ic.Apply(r1.data(), z1.data());
  ic.Apply(r2.data(), z2.data());
  double r2z1 = 0, r1z2 = 0, r1z1 = 0, scale = 0;
  for (size_t i = 0; i < n; ++i) {
    r2z1 += r2[i] * z1[i];
    r1z2 += r1[i] * z2[i];
    r1z1 += r1[i] * z1[i];
    scale += std::fabs(r1[i] * z2[i]);
  }
  EXPECT_NEAR(r2z1, r1z2, 1e-10 * scale);  // M^-1 symmetric (up to rounding)
  EXPECT_GT(r1z1, 0.0);                    // and positive
}

TEST(SolveIcTest, ShiftDoublesUntilTheFactorExists) {
  // [[1, 2], [2, 1]] is indefinite; scaled by S it is [[1, 2], [2, 1]] / sqrt(5),
  // whose IC(0) = Cholesky exists once (1/sqrt(5) + s)^2 > 4/5: s > 0.447.
  CsrbfMatrix a(2, 2);
  a.insert(0, 0) = 1;
  a.insert(1, 0) = 2;
  a.insert(0, 1) = 2;
  a.insert(1, 1) = 1;
  a.makeCompressed();
  IncompleteCholeskyPreconditioner ic;
  const double first = 1e-9;
  ASSERT_TRUE(ic.Compute(a, first).ok());
  const double k = std::log2(ic.shift() / first);  // first * 2^k, the first that works
  EXPECT_NEAR(k, std::round(k), 1e-9);
  EXPECT_GT(ic.shift(), 0.447);
  EXPECT_LT(ic.shift(), 2 * 0.448);
}

TEST(SolveIcTest, ThreadedProductMatchesEigen) {
  const CsrbfMatrix a = TorusMatrix(2.0);
  const Eigen::Index n = a.cols();
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd ref = a * x;
  for (int threads : {1, 2, 3}) {
    Eigen::VectorXd y(n);
    const double xy = MultiplySymmetric(a, x.data(), y.data(), threads);
    EXPECT_LT((y - ref).norm(), 1e-12 * ref.norm()) << threads;
    EXPECT_NEAR(xy, x.dot(ref), 1e-10 * std::fabs(x.dot(ref)));
  }
  // Exactly symmetric as assembled (each pair's value from the same |d|^2).
  const CsrbfMatrix at = a.transpose();
  EXPECT_EQ((a - at).norm(), 0.0);
}

}  // namespace
}  // namespace csrbf
