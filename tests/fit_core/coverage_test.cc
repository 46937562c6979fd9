// Coverage (implicit.h): the number of centers whose support contains a
// query, found in the evaluator's own grid pass. Checked against a count over
// every center, and for what it must not change: the values, the work, the
// work limit's outcome.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "csrbf/implicit.h"
#include "csrbf/kernel.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

// Centers in a slab of [-1, 1]^2 x [-0.25, 0.25] with random coefficients,
// and queries in a box twice as large (many outside every support) or near
// a center.
struct Scene {
  std::vector<Vec3> centers, queries;
  std::vector<double> lambda;
};

Scene MakeScene(size_t centers, size_t queries, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s;
  for (size_t i = 0; i < centers; ++i) {
    s.centers.push_back({u(rng), u(rng), 0.25 * u(rng)});
    s.lambda.push_back(u(rng));
  }
  // Half anywhere, half within 0.02 per axis of a center (near the data).
  for (size_t i = 0; i < queries; ++i) {
    if (i % 2) {
      s.queries.push_back({2 * u(rng), 2 * u(rng), u(rng)});
    } else {
      const Vec3 offset{0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)};
      s.queries.push_back(s.centers[i % centers] + offset);
    }
  }
  return s;
}

uint32_t BruteCoverage(const std::vector<Vec3>& centers, double sigma, const Vec3& x) {
  uint32_t n = 0;
  for (const Vec3& c : centers) n += SquaredDistance(x, c) < sigma * sigma;
  return n;
}

TEST(CoverageTest, CountsTheCentersWithinSigmaOfEveryQuery) {
  const Scene s = MakeScene(3000, 4000, static_cast<uint32_t>(testing::TestSeed()));
  for (double sigma : {0.02, 0.15, 5.0}) {  // sparse, typical, spanning everything
    auto f = Implicit::Create(Kernel::kC2, sigma, s.centers, s.lambda);
    ASSERT_TRUE(f.ok());
    std::vector<double> v(s.queries.size());
    std::vector<Vec3> g(s.queries.size());
    std::vector<uint32_t> cov(s.queries.size(), 77);
    ASSERT_TRUE(f->EvaluateMany(s.queries, v, g, cov).ok());
    size_t outside = 0, inside = 0;
    for (size_t i = 0; i < s.queries.size(); ++i) {
      const Vec3& x = s.queries[i];
      ASSERT_EQ(cov[i], BruteCoverage(s.centers, sigma, x)) << i << " sigma " << sigma;
      EXPECT_EQ(cov[i], f->CountCentersInSupport(x));
      uint32_t one = 99, two = 99;
      Vec3 grad;
      EXPECT_EQ(f->Value(x, nullptr, &one), v[i]);
      EXPECT_EQ(f->ValueAndGradient(x, &grad, nullptr, &two), v[i]);
      EXPECT_EQ(one, cov[i]);
      EXPECT_EQ(two, cov[i]);
      if (cov[i] == 0) {
        // What coverage 0 is there to tell apart: f and grad f vanish.
        EXPECT_EQ(v[i], 0.0);
        EXPECT_EQ(g[i], (Vec3{0, 0, 0}));
        ++outside;
      } else {
        ++inside;
      }
    }
    // The scene has both kinds, except where sigma spans every query.
    if (sigma < 1) {
      EXPECT_GT(outside, 100u) << sigma;
    }
    EXPECT_GT(inside, 100u) << sigma;
  }
}

TEST(CoverageTest, ChangesNeitherValuesNorWorkAndIsThreadIndependent) {
  const Scene s = MakeScene(2000, 5000, 7);
  auto f = Implicit::Create(Kernel::kC4, 0.2, s.centers, s.lambda);
  ASSERT_TRUE(f.ok());
  const size_t n = s.queries.size();
  std::vector<double> v0(n), v1(n), v3(n);
  std::vector<Vec3> g0(n), g1(n), g3(n);
  std::vector<uint32_t> c1(n), c3(n), c_values_only(n);
  uint64_t t0 = 0, t1 = 0, t3 = 0;
  ASSERT_TRUE(f->EvaluateMany(s.queries, v0, g0, 1, 0, &t0).ok());
  ASSERT_TRUE(f->EvaluateMany(s.queries, v1, g1, c1, 1, 0, &t1).ok());
  ASSERT_TRUE(f->EvaluateMany(s.queries, v3, g3, c3, 3, 0, &t3).ok());
  ASSERT_TRUE(f->EvaluateMany(s.queries, v3, {}, c_values_only, 2).ok());
  EXPECT_EQ(v0, v1);
  EXPECT_EQ(g0, g1);
  EXPECT_EQ(t0, t1);  // no center test more
  EXPECT_EQ(t1, t3);
  EXPECT_EQ(v1, v3);
  EXPECT_EQ(c1, c3);
  EXPECT_EQ(c1, c_values_only);
  // A coverage span of the wrong size is refused like the other outputs.
  std::vector<uint32_t> short_cov(n - 1);
  EXPECT_EQ(f->EvaluateMany(s.queries, v1, g1, short_cov).code(), ErrorCode::kInvalidArgument);
}

TEST(CoverageTest, ObeysTheWorkLimitAsEvaluationDoes) {
  const Scene s = MakeScene(1000, 2000, 9);
  auto wide = Implicit::Create(Kernel::kC2, 10.0, s.centers, s.lambda);  // every query tests all
  ASSERT_TRUE(wide.ok());
  const size_t n = s.queries.size();
  std::vector<double> v(n);
  std::vector<uint32_t> cov(n);
  ASSERT_TRUE(wide->EvaluateMany(s.queries, v, {}, cov, 2, n * 1000).ok());
  for (uint32_t c : cov) EXPECT_EQ(c, 1000u);
  for (int threads : {1, 2}) {
    EXPECT_EQ(wide->EvaluateMany(s.queries, v, {}, cov, threads, n * 1000 - 1).code(),
              ErrorCode::kLimitExceeded)
        << threads;
  }
}

TEST(CoverageTest, IsZeroForNonFiniteAndFarQueriesAndWithoutCenters) {
  auto f = Implicit::Create(Kernel::kC2, 1.0, {{0, 0, 0}}, std::vector<double>{1});
  ASSERT_TRUE(f.ok());
  uint32_t c = 5;
  EXPECT_TRUE(std::isnan(f->Value({NAN, 0, 0}, nullptr, &c)));
  EXPECT_EQ(c, 0u);
  c = 5;
  EXPECT_EQ(f->Value({1e308, 0, 0}, nullptr, &c), 0.0);
  EXPECT_EQ(c, 0u);
  c = 5;
  (void)f->Value({0.999, 0, 0}, nullptr, &c);
  EXPECT_EQ(c, 1u);
  c = 5;
  (void)f->Value({1.0, 0, 0}, nullptr, &c);  // the support is open: |x - c| < sigma
  EXPECT_EQ(c, 0u);
  auto empty = Implicit::Create(Kernel::kC2, 1.0, {}, std::vector<double>{});
  ASSERT_TRUE(empty.ok());
  c = 5;
  EXPECT_EQ(empty->Value({0, 0, 0}, nullptr, &c), 0.0);
  EXPECT_EQ(c, 0u);
}

// The support weight (implicit.h): sum of phi(|x - c| / sigma) / phi(0) over
// the centers, found in the value's own pass. Checked against a sum over
// every center for each kernel (C4's phi(0) is 3), and the value against
// Value bit for bit.
TEST(SupportWeightTest, IsTheNormalizedKernelSumAndLeavesTheValueUnchanged) {
  const Scene s = MakeScene(2000, 3000, static_cast<uint32_t>(testing::TestSeed()));
  for (Kernel k : {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6}) {
    for (double sigma : {0.02, 0.15, 5.0}) {
      auto f = Implicit::Create(k, sigma, s.centers, s.lambda);
      ASSERT_TRUE(f.ok());
      size_t zero = 0;
      for (const Vec3& x : s.queries) {
        double brute = 0;
        for (const Vec3& c : s.centers) brute += KernelValue(k, std::sqrt(SquaredDistance(x, c)) / sigma);
        brute /= KernelValue(k, 0.0);
        double w = -1;
        uint64_t tests = 0, value_tests = 0;
        const double v = f->ValueAndSupportWeight(x, &w, &tests);
        EXPECT_EQ(v, f->Value(x, &value_tests));
        EXPECT_EQ(tests, value_tests);
        EXPECT_NEAR(w, brute, 1e-12 * std::max(1.0, brute));
        zero += w == 0;
      }
      if (sigma == 0.02) {
        EXPECT_GT(zero, 0u);  // queries outside every support
      }
    }
  }
}

TEST(SupportWeightTest, IsOneAtALoneCenterAndZeroOutsideItsSupport) {
  for (Kernel k : {Kernel::kC2, Kernel::kC4}) {
    auto f = Implicit::Create(k, 0.5, {{0, 0, 0}}, std::vector<double>{-2});
    ASSERT_TRUE(f.ok());
    double w = -1;
    EXPECT_EQ(f->ValueAndSupportWeight({0, 0, 0}, &w), -2 * KernelValue(k, 0.0));
    EXPECT_EQ(w, 1.0);
    (void)f->ValueAndSupportWeight({0.2, 0, 0}, &w);
    EXPECT_DOUBLE_EQ(w, KernelValue(k, 0.4) / KernelValue(k, 0.0));
    (void)f->ValueAndSupportWeight({0.5, 0, 0}, &w);
    EXPECT_EQ(w, 0.0);
    w = -1;
    EXPECT_TRUE(std::isnan(f->ValueAndSupportWeight({0, NAN, 0}, &w)));
    EXPECT_EQ(w, 0.0);
  }
}

}  // namespace
}  // namespace csrbf
