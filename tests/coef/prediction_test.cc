// The decoder-side prediction of the lossless mode (spec §10.3, §10.4):
// bit-exact predicted round trips, the iteration byte, the
// pair budget, and robustness of predicted streams.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "codec/coef/coef_prediction.h"
#include "csrbf/coefficient_coder.h"
#include "fit/implicit/kernel_phi.h"
#include "tests/coef/coef_test_data.h"

namespace csrbf {
namespace {

std::vector<uint32_t> Bits(const std::vector<float>& v) {
  std::vector<uint32_t> b(v.size());
  for (size_t i = 0; i < v.size(); ++i) b[i] = std::bit_cast<uint32_t>(v[i]);
  return b;
}

// N points on a unit sphere (Fibonacci lattice), outward normals; with
// sigma = 0.5 each center has ~50 neighbours, like a beta = 2 fit.
struct Sphere : testing::PointSet {
  CoefficientGeometry geometry(double sigma = 0.5, double delta = 0.05,
                               Kernel kernel = Kernel::kC2) const {
    return Geometry(sigma, delta, kernel);
  }
};
Sphere MakeSphere(uint32_t n) {
  Sphere s;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (uint32_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), a = golden * i;
    // Rounded to 2^-20 so that the libm's last bit does not change the
    // geometry (FixedGeometryPredictionIsStable hashes the prediction).
    auto q = [](double v) { return std::round(std::ldexp(v, 20)) / 1048576.0; };
    const Vec3 p{q(r * std::cos(a)), q(r * std::sin(a)), q(z)};
    s.positions.push_back(p);
    s.normals.push_back(p);
    s.halvings.push_back(uint8_t(i % 7 == 0));  // some halved partners (spec §5.3)
  }
  return s;
}

// Coefficients near the fit's solution, so that prediction pays: the 32-
// iteration prediction with every value perturbed by a relative 2^-12.
std::vector<float> NearSolution(const Sphere& s, uint64_t seed) {
  const uint32_t n = uint32_t(s.positions.size());
  auto p = PredictCoefficients(s.geometry(), n, 32, ~uint64_t{0} >> 8);
  EXPECT_TRUE(p.ok());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<float> lambda(2 * n);
  for (uint32_t t = 0; t < 2 * n; ++t) {
    const size_t i = (t >> 1) + (t & 1) * n;  // spec §10.1
    lambda[i] = float(double((*p)[t]) * (1.0 + std::ldexp(u(rng), -12)));
  }
  return lambda;
}

CoefficientCoding Ppm(int k, int iterations) {
  return {CoefficientMode::kLosslessPpm, 0, k, iterations};
}

// More iterations predict better: the mean log2 relative error against a
// 32-iteration reference falls, and 1 iteration already beats lambda = 0.
TEST(CoefPrediction, ConvergesTowardsTheSolution) {
  const Sphere s = MakeSphere(300);
  auto ref = PredictCoefficients(s.geometry(), 300, 32, ~uint64_t{0} >> 8);
  ASSERT_TRUE(ref.ok());
  double previous = 0;
  for (int k : {1, 4, 8, 16}) {
    auto p = PredictCoefficients(s.geometry(), 300, k, ~uint64_t{0} >> 8);
    ASSERT_TRUE(p.ok());
    double sum = 0;
    for (size_t t = 0; t < p->size(); ++t) {
      sum += std::log2(std::fabs(double((*p)[t]) - double((*ref)[t])) / std::fabs((*ref)[t]) +
                       1e-12);
    }
    sum /= double(p->size());
    EXPECT_LT(sum, previous) << k;
    previous = sum;
  }
}

// spec §10.12.3: the preconditioner solves each {surface, partner} block
// exactly. With the points farther apart than sigma, Phi is block diagonal,
// so one iteration already gives the analytic solution of every 2 x 2 system
// [[1, a], [a, 1]] (on, off) = (0, s): on = -a s / (1 - a^2), off = s / (1 - a^2).
TEST(CoefPrediction, BlockPreconditionerSolvesIsolatedDipolesInOneIteration) {
  Sphere s;
  for (int i = 0; i < 50; ++i) {
    s.positions.push_back({1.5 * (i % 7), 1.5 * (i / 7), 0.0});
    s.normals.push_back({0, 0, 1});
    s.halvings.push_back(uint8_t(i % 3));
  }
  auto p = PredictCoefficients(s.geometry(0.5), 50, 1, ~uint64_t{0} >> 8);
  ASSERT_TRUE(p.ok());
  for (int i = 0; i < 50; ++i) {
    const double step = std::ldexp(0.05, -(i % 3));
    const double a = kernel_internal::Phi(Kernel::kC2, step / 0.5);
    const double on = -a * step / (1 - a * a), off = step / (1 - a * a);
    EXPECT_NEAR((*p)[2 * i], on, 1e-6 * std::fabs(on)) << i;
    EXPECT_NEAR((*p)[2 * i + 1], off, 1e-6 * off) << i;
  }
}

// The prediction is part of the format: its bit patterns for a fixed geometry
// must not change unless spec §10.4 does (then update the constant).
// At K = 16 this small system is nearly converged (the hash then mostly
// checks the pairs and the kernel); K = 3 stops far from the solution, so it
// also pins the preconditioner and the order of every sum.
TEST(CoefPrediction, FixedGeometryPredictionIsStable) {
  const Sphere s = MakeSphere(200);
  for (const auto& [iterations, expected] :
       {std::pair<int, uint64_t>{16, 0x0269b245e5cae571ull}, {3, 0x495505acc5eccbdbull}}) {
    auto p = PredictCoefficients(s.geometry(), 200, iterations, ~uint64_t{0} >> 8);
    ASSERT_TRUE(p.ok());
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the bit patterns
    for (uint32_t b : Bits(*p)) {
      for (int k = 0; k < 4; ++k) h = (h ^ ((b >> (8 * k)) & 255)) * 1099511628211ull;
    }
    EXPECT_EQ(h, expected) << iterations << " iterations: " << std::hex << h;
  }
}

TEST(CoefPrediction, PredictedRoundTripsAreBitExact) {
  const Sphere s = MakeSphere(400);
  const auto lambda = NearSolution(s, testing::TestSeed(11));
  auto plain = EncodeCoefficients(Ppm(0, 0), lambda, s.geometry(), nullptr);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ((*plain)[0], 0);
  for (int k : {0, 1, 2}) {
    for (int iterations : {1, 8, 16, 32}) {
      SCOPED_TRACE(::testing::Message() << "k " << k << " K " << iterations);
      std::vector<float> decoded;
      auto enc = EncodeCoefficients(Ppm(k, iterations), lambda, s.geometry(), &decoded);
      ASSERT_TRUE(enc.ok()) << enc.status().ToString();
      EXPECT_TRUE((*enc)[0] == 0 || (*enc)[0] == iterations);
      if (iterations >= 8) {
        EXPECT_EQ((*enc)[0], iterations);
        EXPECT_LT(enc->size(), plain->size());
      }
      EXPECT_EQ(Bits(decoded), Bits(lambda));
      auto dec = DecodeCoefficients(Ppm(k, -1), 400, s.geometry(), *enc, 7);
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      EXPECT_EQ(Bits(*dec), Bits(lambda));
    }
  }
}

// Prediction from geometry alone never makes the payload larger than K = 0,
// and positions-only geometry (the previous API) always gives K = 0.
TEST(CoefPrediction, FallsBackToPlainCoding) {
  const Sphere s = MakeSphere(300);
  const auto noise = testing::SyntheticCoefficients(300, testing::TestSeed(12));
  auto a = EncodeCoefficients(Ppm(1, 16), noise, s.geometry(), nullptr);
  auto b = EncodeCoefficients(Ppm(1, 0), noise, s.geometry(), nullptr);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LE(a->size(), b->size());
  const auto near = NearSolution(s, 3);
  auto c = EncodeCoefficients(Ppm(1, 16), near, CoefficientGeometry(), nullptr);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)[0], 0);
}

TEST(CoefPrediction, RejectsImpossibleStreams) {
  const Sphere s = MakeSphere(300);
  const auto lambda = NearSolution(s, 4);
  auto enc = EncodeCoefficients(Ppm(1, 16), lambda, s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  ASSERT_EQ((*enc)[0], 16);
  // No geometry: a predicted stream cannot be decoded.
  auto no_geom = DecodeCoefficients(Ppm(1, -1), 300, {}, *enc, 50);
  ASSERT_FALSE(no_geom.ok());
  EXPECT_EQ(no_geom.status().code(), ErrorCode::kCorrupt);
  EXPECT_EQ(no_geom.status().offset(), 50u);
  // Invalid geometry fields.
  auto bad_sigma = DecodeCoefficients(Ppm(1, -1), 300, s.geometry(NAN), *enc, 0);
  EXPECT_EQ(bad_sigma.status().code(), ErrorCode::kCorrupt);
  // K above 32.
  Bytes big = *enc;
  big[0] = 33;
  EXPECT_EQ(DecodeCoefficients(Ppm(1, -1), 300, s.geometry(), big, 0).status().code(),
            ErrorCode::kCorrupt);
  // spec §10.4.4: a support that makes every center a neighbour of every
  // other (~180,000 pairs) is far above 64 pairs per payload byte.
  auto budget = DecodeCoefficients(Ppm(1, -1), 300, s.geometry(100.0), *enc, 0);
  ASSERT_FALSE(budget.ok());
  EXPECT_EQ(budget.status().code(), ErrorCode::kLimitExceeded);
  // An empty payload.
  EXPECT_FALSE(DecodeCoefficients(Ppm(1, -1), 0, s.geometry(), Bytes{}, 0).ok());
}

// The pairs of spec §10.12.1 counted by brute force over every {t, u}, with
// the spec's own test (rho = sqrt((ex^2 + ey^2) + ez^2) / sigma < 1).
uint64_t BruteForcePairs(const CoefficientGeometry& g) {
  const std::span<const Vec3> c = g.centers;
  uint64_t pairs = 0;
  for (size_t t = 0; t < c.size(); ++t) {
    for (size_t u = t + 1; u < c.size(); ++u) {
      const double ex = c[u].x - c[t].x, ey = c[u].y - c[t].y, ez = c[u].z - c[t].z;
      pairs += std::sqrt(ex * ex + ey * ey + ez * ez) / g.sigma < 1.0;
    }
  }
  return pairs;
}

// The grid is only a search structure: the dense cell table, the sorted-array
// search of sparse sets and a brute-force scan find the same pairs, and the
// two searches give bit-identical predictions. A lattice whose spacing is a
// quarter of sigma puts many centers at exactly sigma and on cell borders.
TEST(CoefPrediction, GridFindsExactlyTheSpecPairs) {
  Sphere lattice;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      lattice.positions.push_back({0.125 * i, 0.125 * j, 0.0625 * ((i + j) % 3)});
      lattice.normals.push_back({0, 0, 1});
      lattice.halvings.push_back(uint8_t((i * j) % 5 == 0));
    }
  }
  std::mt19937_64 rng(testing::TestSeed(21));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sphere cloud = MakeSphere(300);
  for (Vec3& p : cloud.positions) p = {p.x + 0.03 * u(rng), p.y + 0.03 * u(rng), p.z};
  // Two far clusters: a sparse bounding box (the sorted-array search).
  Sphere clusters = MakeSphere(150);
  for (size_t i = 0; i < clusters.positions.size(); i += 2) clusters.positions[i].x += 1e4;
  for (const Sphere* s : {&lattice, &cloud, &clusters}) {
    const uint32_t n = uint32_t(s->positions.size());
    const CoefficientGeometry g = s->geometry(0.5);
    uint64_t dense_pairs = 0, sorted_pairs = 0;
    auto dense = PredictCoefficients(g, n, 4, ~uint64_t{0} >> 8, &dense_pairs, true);
    auto sorted = PredictCoefficients(g, n, 4, ~uint64_t{0} >> 8, &sorted_pairs, false);
    ASSERT_TRUE(dense.ok() && sorted.ok());
    const uint64_t brute = BruteForcePairs(g);
    EXPECT_GT(brute, 4u * n);
    EXPECT_EQ(dense_pairs, brute);
    EXPECT_EQ(sorted_pairs, brute);
    EXPECT_EQ(Bits(*dense), Bits(*sorted));
  }
}

// Coincident centers make every candidate a pair: the budget stops the search
// early on both grid paths, long before the n^2 / 2 pairs are stored.
TEST(CoefPrediction, CoincidentCentersHitTheBudget) {
  Sphere s = MakeSphere(4000);
  for (Vec3& p : s.positions) p = {0.25, 0.25, 0.25};
  for (bool dense : {true, false}) {
    auto p = PredictCoefficients(s.geometry(), 4000, 16, 48 * 2000, nullptr, dense);
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.status().code(), ErrorCode::kLimitExceeded);
  }
  Bytes payload{16};
  payload.resize(2000, 0);
  auto dec = DecodeCoefficients(Ppm(1, -1), 4000, s.geometry(), payload, 0);
  ASSERT_FALSE(dec.ok());
  EXPECT_EQ(dec.status().code(), ErrorCode::kLimitExceeded);
}

// spec §10.12.3: a partner on its center (a halving so large that s_i
// underflows, or delta = 0) makes its 2 x 2 block singular; the block then
// uses a_i = 0 and the prediction stays finite and still pays elsewhere.
TEST(CoefPrediction, CoincidentPartnersKeepThePreconditionerDefined) {
  Sphere s = MakeSphere(300);
  for (size_t i = 0; i < 300; i += 5) s.halvings[i] = 250;  // 0.05 * 2^-250: rho ~ 1e-76
  auto p = PredictCoefficients(s.geometry(), 300, 16, ~uint64_t{0} >> 8);
  ASSERT_TRUE(p.ok());
  for (float x : *p) EXPECT_TRUE(std::isfinite(x));
  const auto lambda = NearSolution(s, testing::TestSeed(31));
  auto enc = EncodeCoefficients(Ppm(1, 16), lambda, s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  EXPECT_EQ((*enc)[0], 16);
  auto dec = DecodeCoefficients(Ppm(1, -1), 300, s.geometry(), *enc, 0);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(Bits(*dec), Bits(lambda));
  Sphere flat = MakeSphere(100);
  auto zero = PredictCoefficients(flat.geometry(0.5, 0.0, Kernel::kC4),
                                  100, 8, ~uint64_t{0} >> 8);
  ASSERT_TRUE(zero.ok());  // d = 0: the iteration stops at once, P = 0
  for (float x : *zero) EXPECT_EQ(x, 0.0f);
}

// Non-finite or degenerate geometry never crashes the prediction.
TEST(CoefPrediction, HostileGeometry) {
  Sphere s = MakeSphere(100);
  s.positions[3] = {NAN, 0, 0};
  s.positions[4] = {INFINITY, -INFINITY, 0};
  s.normals[5] = {NAN, NAN, NAN};
  for (int i = 10; i < 60; ++i) s.positions[i] = s.positions[9];  // coincident centers
  auto p = PredictCoefficients(s.geometry(), 100, 32, ~uint64_t{0} >> 8);
  ASSERT_TRUE(p.ok());
  for (float x : *p) EXPECT_TRUE(std::isfinite(x));
  const auto lambda = testing::SyntheticCoefficients(100, 9);
  Bytes payload{32};
  payload.resize(400, 0x5A);
  auto dec = DecodeCoefficients(Ppm(1, -1), 100, s.geometry(), payload, 0);
  if (dec.ok()) {
    for (float x : *dec) EXPECT_TRUE(std::isfinite(x));
  }
}

// Every truncation and every single-bit flip of a predicted stream gives a
// clean error or a finite decode of the right size (run under ASan/UBSan in CI).
TEST(CoefPrediction, TruncationsAndBitFlips) {
  const Sphere s = MakeSphere(40);
  const auto lambda = NearSolution(s, 5);
  auto enc = EncodeCoefficients(Ppm(2, 16), lambda, s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  ASSERT_EQ((*enc)[0], 16);
  size_t failures = 0;
  for (size_t len = 0; len < enc->size(); ++len) {
    Bytes cut(enc->begin(), enc->begin() + len);
    auto dec = DecodeCoefficients(Ppm(2, -1), 40, s.geometry(), cut, 0);
    if (!dec.ok()) ++failures;
  }
  EXPECT_GT(failures, 0u);
  for (size_t bit = 0; bit < 8 * enc->size(); ++bit) {
    Bytes flipped = *enc;
    flipped[bit / 8] ^= uint8_t(1u << (bit % 8));
    auto dec = DecodeCoefficients(Ppm(2, -1), 40, s.geometry(), flipped, 0);
    if (dec.ok()) {
      ASSERT_EQ(dec->size(), 80u);
      for (float x : *dec) EXPECT_TRUE(std::isfinite(x));
    }
  }
}

}  // namespace
}  // namespace csrbf
