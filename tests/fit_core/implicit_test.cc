#include "csrbf/implicit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "csrbf/kernel.h"
#include "csrbf/offsurface.h"
#include "csrbf/psnr.h"

namespace csrbf {
namespace {

uint32_t Seed() {
  const char* s = std::getenv("CSRBF_SEED");
  const uint32_t seed = s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : 12345u;
  std::printf("CSRBF_SEED=%u\n", seed);
  return seed;
}

constexpr Kernel kAll[] = {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6};

struct Random {
  std::vector<Vec3> centers;
  std::vector<double> lambda;
};

Random MakeRandom(size_t m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Random r;
  for (size_t i = 0; i < m; ++i) {
    r.centers.push_back({u(rng), u(rng), 0.5 * u(rng)});
    r.lambda.push_back(u(rng));
  }
  return r;
}

double BruteValue(Kernel k, double sigma, const Random& r, const Vec3& x) {
  double f = 0;
  for (size_t j = 0; j < r.centers.size(); ++j) {
    f += r.lambda[j] * KernelValue(k, Norm(x - r.centers[j]) / sigma);
  }
  return f;
}

TEST(ImplicitTest, RejectsBadArguments) {
  EXPECT_FALSE(Implicit::Create(Kernel::kC2, 0.0, {{0, 0, 0}}, std::vector<float>{1}).ok());
  EXPECT_FALSE(Implicit::Create(Kernel::kC2, -1, {{0, 0, 0}}, std::vector<float>{1}).ok());
  EXPECT_FALSE(
      Implicit::Create(Kernel::kC2, std::nan(""), {{0, 0, 0}}, std::vector<float>{1}).ok());
  EXPECT_FALSE(Implicit::Create(Kernel::kC2, 1, {{0, 0, 0}}, std::vector<float>{1, 2}).ok());
  EXPECT_FALSE(Implicit::Create(static_cast<Kernel>(7), 1, {{0, 0, 0}}, std::vector<float>{1}).ok());
  EXPECT_FALSE(Implicit::Create(Kernel::kC2, 1, {{std::numeric_limits<double>::infinity(), 0, 0}},
                                std::vector<float>{1})
                   .ok());
  EXPECT_FALSE(Implicit::Create(Kernel::kC2, 1, {{0, 0, 0}}, std::vector<float>{NAN}).ok());
  auto empty = Implicit::Create(Kernel::kC2, 1, {}, std::vector<float>{});
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->Value({0, 0, 0}), 0.0);
  EXPECT_TRUE(std::isinf(empty->NearestCenterDistance({0, 0, 0})));
}

TEST(ImplicitTest, GridMatchesBruteForce) {
  const Random r = MakeRandom(3000, Seed());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (Kernel k : kAll) {
    for (double sigma : {0.05, 0.2, 3.0}) {
      auto f = Implicit::Create(k, sigma, r.centers, r.lambda);
      ASSERT_TRUE(f.ok());
      for (int q = 0; q < 200; ++q) {
        const Vec3 x{u(rng), u(rng), u(rng)};
        const double brute = BruteValue(k, sigma, r, x);
        EXPECT_NEAR(f->Value(x), brute, 1e-12 * (1 + std::fabs(brute)));
        Vec3 g;
        EXPECT_EQ(f->ValueAndGradient(x, &g), f->Value(x));
      }
    }
  }
}

TEST(ImplicitTest, GradientAndHessianMatchFiniteDifferences) {
  const Random r = MakeRandom(400, 99);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (Kernel k : {Kernel::kC2, Kernel::kC4, Kernel::kC6}) {
    auto f = Implicit::Create(k, 0.4, r.centers, r.lambda);
    ASSERT_TRUE(f.ok());
    for (int q = 0; q < 50; ++q) {
      const Vec3 x{u(rng), u(rng), 0.4 * u(rng)};
      Vec3 g, g2;
      Mat3 h;
      const double v = f->ValueGradientHessian(x, &g, &h);
      EXPECT_EQ(v, f->ValueAndGradient(x, &g2));
      const double e = 1e-6;
      for (int a = 0; a < 3; ++a) {
        Vec3 xp = x, xm = x;
        xp[a] += e;
        xm[a] -= e;
        const double fd = (f->Value(xp) - f->Value(xm)) / (2 * e);
        const double scale = 1 + std::fabs(fd);
        EXPECT_NEAR(g[a], fd, 1e-6 * scale) << "kernel " << int(k);
        EXPECT_NEAR(g2[a], g[a], 1e-12 * scale);
        Vec3 gp, gm;
        f->ValueAndGradient(xp, &gp);
        f->ValueAndGradient(xm, &gm);
        for (int b = 0; b < 3; ++b) {
          const double fdh = (gp[b] - gm[b]) / (2 * e);
          EXPECT_NEAR(h[a][b], fdh, 1e-5 * (1 + std::fabs(fdh))) << "kernel " << int(k);
          EXPECT_DOUBLE_EQ(h[a][b], h[b][a]);
        }
      }
    }
  }
}

TEST(ImplicitTest, C2GradientAtACenterIsFinite) {
  auto f = Implicit::Create(Kernel::kC2, 1.0, {{0, 0, 0}, {0.5, 0, 0}}, std::vector<double>{1, -1});
  ASSERT_TRUE(f.ok());
  Vec3 g;
  Mat3 h;
  f->ValueGradientHessian({0, 0, 0}, &g, &h);
  // Only the second center contributes: psi(0.5) * (x - c) / sigma^2.
  EXPECT_DOUBLE_EQ(g.x, -1 * KernelPsi(Kernel::kC2, 0.5) * -0.5);
  EXPECT_TRUE(std::isfinite(h[0][0]));
}

TEST(ImplicitTest, NearestCenterDistanceMatchesBruteForce) {
  const Random r = MakeRandom(500, 5);
  auto f = Implicit::Create(Kernel::kC2, 0.05, r.centers, r.lambda);
  ASSERT_TRUE(f.ok());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int q = 0; q < 300; ++q) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    double best = std::numeric_limits<double>::infinity();
    size_t inside = 0;
    for (const Vec3& c : r.centers) {
      best = std::min(best, Norm(x - c));
      inside += SquaredDistance(x, c) < 0.05 * 0.05;
    }
    EXPECT_DOUBLE_EQ(f->NearestCenterDistance(x), best);
    EXPECT_EQ(f->CountCentersInSupport(x), inside);
  }
}

TEST(ImplicitTest, NonFiniteQueriesGiveNan) {
  auto f = Implicit::Create(Kernel::kC2, 1.0, {{0, 0, 0}}, std::vector<float>{1});
  ASSERT_TRUE(f.ok());
  Vec3 g;
  EXPECT_TRUE(std::isnan(f->Value({NAN, 0, 0})));
  EXPECT_TRUE(std::isnan(f->ValueAndGradient({0, INFINITY, 0}, &g)));
  EXPECT_EQ(f->Value({1e308, -1e308, 0}), 0.0);  // far away, no overflow in the grid
}

TEST(ImplicitTest, DegenerateSpreadKeepsGridSmall) {
  // Two clusters 1e6 apart with a tiny sigma: the cell budget must hold.
  std::vector<Vec3> c = {{0, 0, 0}, {1e6, 1e6, 1e6}, {0.001, 0, 0}};
  auto f = Implicit::Create(Kernel::kC2, 0.01, c, std::vector<double>{1, 1, 1});
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f->Value({0, 0, 0}), 1 + KernelValue(Kernel::kC2, 0.1), 1e-15);
  EXPECT_DOUBLE_EQ(f->NearestCenterDistance({1e6, 1e6, 1e6 + 3}), 3.0);
}

// Issue 14: the cell-size loop spun forever when the centers' span
// overflowed (centers from a header with bbox_min = -1.7e308, extent
// 1.7e308, sigma 1.7e308, delta 1.6e308, or a unit box with sigma 1.7e308,
// delta 1e308). Such spans are refused; every finite span terminates.
TEST(ImplicitTest, HugeFiniteInputsTerminate) {
  const double big = 1.7e308;
  auto overflow = Implicit::Create(Kernel::kC2, big, {{-big, 0, 0}, {big, 0, 0}},
                                   std::vector<double>{1, -1});
  ASSERT_FALSE(overflow.ok());
  EXPECT_EQ(overflow.status().code(), ErrorCode::kInvalidArgument);
  auto partner = Implicit::Create(Kernel::kC2, big, {{0.5, 0.5, 0.5}, {0.5, 0.5, 0.5 - 1e308}},
                                  std::vector<double>{1, -1});
  ASSERT_TRUE(partner.ok());
  EXPECT_TRUE(std::isfinite(partner->Value({0.5, 0.5, 0.5})));
  EXPECT_FALSE(std::isnan(partner->NearestCenterDistance({0, 0, 1e308})));  // inf: d^2 overflows
  // The widest finite span, a huge sigma, and the smallest sigmas over it
  // (1.25 times 1 or 2 units of the smallest subnormal rounds back to
  // itself: that loop spun too, also for a valid header with sigma 1e-323).
  for (double sigma : {big, 1.0, 5e-324, 1e-323}) {
    auto f = Implicit::Create(Kernel::kC2, sigma, {{-0.8e308, 0, 0}, {0.8e308, 1, -1}, {0, 0, 0}},
                              std::vector<double>{1, 2, 3});
    ASSERT_TRUE(f.ok()) << sigma;
    Vec3 g;
    for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0.8e308, 1, -1}, Vec3{-big, big, 0}}) {
      EXPECT_FALSE(std::isnan(f->ValueAndGradient(x, &g))) << sigma;
      EXPECT_FALSE(std::isnan(g.x) || std::isnan(g.y) || std::isnan(g.z)) << sigma;
      Mat3 h;
      (void)f->ValueGradientHessian(x, &g, &h);
      for (const auto& row : h)
        for (double e : row) EXPECT_FALSE(std::isnan(e)) << sigma;
      EXPECT_FALSE(std::isnan(f->NearestCenterDistance(x))) << sigma;
    }
  }
}

// Work is counted per query, and EvaluateMany stops at its limit with the
// same outcome for any thread count.
TEST(ImplicitTest, CenterTestsAreCountedAndBounded) {
  const Random r = MakeRandom(2000, 19);
  auto wide = Implicit::Create(Kernel::kC2, 10.0, r.centers, r.lambda);  // sigma spans it all
  ASSERT_TRUE(wide.ok());
  uint64_t tests = 0;
  (void)wide->Value({0, 0, 0}, &tests);
  EXPECT_EQ(tests, 2000u);
  std::vector<Vec3> q = MakeRandom(3000, 20).centers;
  std::vector<double> v(q.size());
  std::vector<Vec3> g(q.size());
  uint64_t spent = 0;
  ASSERT_TRUE(wide->EvaluateMany(q, v, g, 1, 3000 * 2000, &spent).ok());
  EXPECT_EQ(spent, 3000u * 2000u);
  for (int threads : {1, 2, 4}) {
    uint64_t partial = 0;
    const Status s = wide->EvaluateMany(q, v, g, threads, 3000 * 2000 - 1, &partial);
    EXPECT_EQ(s.code(), ErrorCode::kLimitExceeded) << threads;
    EXPECT_NE(s.message().find("center tests"), std::string::npos) << s.message();
    EXPECT_LE(partial, 3000u * 2000u);
  }
  // NearestCenterDistance visits each cell and center at most once.
  auto narrow = Implicit::Create(Kernel::kC2, 1e-3, {{0, 0, 0}, {1000, 1000, 1000}},
                                 std::vector<double>{1, 1});
  ASSERT_TRUE(narrow.ok());
  uint64_t work = 0;
  EXPECT_NEAR(narrow->NearestCenterDistance({500, 500, 480}, &work),
              std::sqrt(500.0 * 500 * 2 + 480.0 * 480), 1e-6);
  EXPECT_LE(work, 4096u + 2u);
}

// The nearest-center search is exact and visits each grid cell and center
// at most once on any grid shape: a line, a slab, a cube, with the centers
// clustered in one corner and the query at the far end.
TEST(ImplicitTest, NearestCenterSearchIsBoundedOnEveryGridShape) {
  for (const Vec3 axis_scale : {Vec3{0, 0, 1}, Vec3{1, 0, 1}, Vec3{1, 1, 0}, Vec3{1, 1, 1}}) {
    std::vector<Vec3> c;
    for (int i = 0; i < 400; ++i) {
      const double t = i / 400.0;
      c.push_back(Vec3{axis_scale.x * t, axis_scale.y * t * t, axis_scale.z * (1 - t) * t});
    }
    c.push_back(1000.0 * axis_scale);  // stretches the grid
    auto f = Implicit::Create(Kernel::kC2, 1e-4, c, std::vector<double>(c.size(), 1.0));
    ASSERT_TRUE(f.ok());
    for (const Vec3 x : {Vec3{500, 500, 500}, Vec3{-3, 2, 999}, Vec3{0.5, 0.1, 0.2}}) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& p : c) best = std::min(best, Norm(x - p));
      uint64_t work = 0;
      EXPECT_DOUBLE_EQ(f->NearestCenterDistance(x, &work), best);
      EXPECT_LE(work, std::max<uint64_t>(4 * c.size(), 4096) + c.size());
    }
  }
}

TEST(ImplicitTest, EvaluateManyThreadedMatchesSerial) {
  const Random r = MakeRandom(2000, 17);
  auto f = Implicit::Create(Kernel::kC2, 0.2, r.centers, r.lambda);
  ASSERT_TRUE(f.ok());
  std::vector<Vec3> q = MakeRandom(5000, 18).centers;
  std::vector<double> v1(q.size()), v2(q.size());
  std::vector<Vec3> g1(q.size()), g2(q.size());
  ASSERT_TRUE(f->EvaluateMany(q, v1, g1, 1).ok());
  ASSERT_TRUE(f->EvaluateMany(q, v2, g2, 3).ok());
  EXPECT_EQ(v1, v2);
  EXPECT_EQ(g1, g2);
  EXPECT_FALSE(f->EvaluateMany(q, std::span<double>(v1.data(), 3)).ok());
}

TEST(OffSurfaceTest, BuildCentersIsExactMultiplyAdd) {
  std::vector<Vec3> p = {{0.1, 0.2, 0.3}, {1.0 / 3, -2.0 / 7, 5.5}};
  std::vector<Vec3> n = {{0, 0, 1}, {0.6, 0.0, -0.8}};
  std::vector<uint8_t> h = {0, 3};
  auto c = BuildCenters(p, n, 0.01, h);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->size(), 4u);
  EXPECT_EQ((*c)[0], p[0]);
  EXPECT_EQ((*c)[1], p[1]);
  EXPECT_EQ((*c)[2].z, 0.3 + 0.01 * 1.0);
  const double s = 0.01 / 8;
  EXPECT_EQ(s, std::ldexp(0.01, -3));
  EXPECT_EQ((*c)[3].x, 1.0 / 3 + s * 0.6);
  EXPECT_EQ((*c)[3].z, 5.5 + s * -0.8);
  auto t = BuildTargets(2, 0.01, h);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(*t, (std::vector<double>{0, 0, 0.01, s}));
  EXPECT_FALSE(BuildCenters(p, n, 0.01, std::vector<uint8_t>{0, 4}).ok());
  EXPECT_FALSE(BuildCenters(p, n, 0.01, std::vector<uint8_t>{0}).ok());
  EXPECT_FALSE(BuildCenters(p, std::span<const Vec3>(n.data(), 1), 0.01).ok());
  EXPECT_FALSE(BuildCenters(p, n, 0.0).ok());
  EXPECT_FALSE(BuildCenters(p, n, INFINITY).ok());
}

TEST(PsnrTest, AnalyticPlaneAndHoles) {
  // f(x) = lambda * phi(|x - c|/sigma) of one center: near the center the
  // Taubin distance of x is |phi| / |phi'| * sigma.
  auto f = Implicit::Create(Kernel::kC2, 1.0, {{0, 0, 0}}, std::vector<double>{1});
  ASSERT_TRUE(f.ok());
  std::vector<Vec3> pts = {{0.5, 0, 0}, {0, 0.25, 0}, {3, 0, 0}, {0, 0, 0}};
  const double t1 = KernelValue(Kernel::kC2, 0.5) / std::fabs(KernelDerivative(Kernel::kC2, 0.5));
  const double t2 =
      KernelValue(Kernel::kC2, 0.25) / std::fabs(KernelDerivative(Kernel::kC2, 0.25));
  std::vector<uint8_t> is_center = {0, 1, 0, 1};
  QualityReport q = MeasureQuality(*f, pts, 10.0, is_center);
  EXPECT_EQ(q.points, 4u);
  EXPECT_EQ(q.holes, 1u);                  // (3, 0, 0)
  EXPECT_EQ(q.skipped_zero_gradient, 1u);  // the center itself: grad 0, f = 1
  EXPECT_EQ(q.evaluated, 2u);
  EXPECT_NEAR(q.mean_taubin, (t1 + t2) / 2, 1e-15);
  EXPECT_EQ(q.evaluated_between_centers, 1u);
  EXPECT_NEAR(q.mean_taubin_between_centers, t1, 1e-15);
  EXPECT_NEAR(q.mean_with_penalty, (t1 + t2 + 3.0 + 0.0) / 4, 1e-15);
  EXPECT_NEAR(q.psnr_db, 20 * std::log10(10.0 / ((t1 + t2) / 2)), 1e-12);
  EXPECT_DOUBLE_EQ(BoundingBoxDiagonal(pts), std::sqrt(9.0 + 0.0625));
  EXPECT_TRUE(std::isinf(PsnrFromDistance(1, 0)));
}

}  // namespace
}  // namespace csrbf
