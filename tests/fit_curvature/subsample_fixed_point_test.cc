// The subsampler's fixed-point phi sums (subsample.h, "Arithmetic"): the
// overflow bound, the term's range and rounding, and the property they buy:
// every removal's cost equals its recomputation from scratch over the
// points present at that moment, bit for bit (no drift of incremental sums).
// Synthetic input, so it runs without the shared data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "csrbf/subsample.h"
#include "fit/subsample/wendland_c2.h"

namespace csrbf {
namespace {

using subsample_internal::FixedFracBits;
using subsample_internal::PhiC2;
using subsample_internal::PhiFixed;

TEST(SubsampleFixedPointTest, NoSumCanOverflow) {
  for (uint64_t n : {uint64_t{2}, uint64_t{3}, uint64_t{35947}, uint64_t{1} << 20,
                     (uint64_t{1} << 20) + 1, (uint64_t{1} << 32) - 2}) {
    const int k = FixedFracBits(n);
    // N_i <= n terms of at most 2^k each.
    const unsigned __int128 worst = static_cast<unsigned __int128>(n) << k;
    EXPECT_LT(worst, static_cast<unsigned __int128>(1) << 62) << "n = " << n;
    EXPECT_GE(k, 30) << "n = " << n;
  }
  EXPECT_EQ(FixedFracBits(35947), 46);
}

TEST(SubsampleFixedPointTest, TermIsPhiRoundedToTheGrid) {
  const int k = FixedFracBits(35947);
  const double scale = std::ldexp(1.0, k);
  EXPECT_EQ(PhiFixed(0.0, scale), int64_t{1} << k);
  EXPECT_EQ(PhiFixed(1.0, scale), 0);
  EXPECT_EQ(PhiFixed(1.5, scale), 0);
  int64_t previous = PhiFixed(0.0, scale);
  for (int i = 1; i <= 100000; ++i) {
    const double r = i / 100000.0;
    const int64_t q = PhiFixed(r, scale);
    ASSERT_LE(q, previous) << "r = " << r;  // phi falls on [0, 1]
    ASSERT_LE(std::fabs(static_cast<double>(q) - PhiC2(r) * scale), 0.5 + 1e-3) << "r = " << r;
    previous = q;
  }
}

TEST(SubsampleFixedPointTest, EveryCostEqualsItsRecomputationFromScratch) {
  const char* env = std::getenv("CSRBF_SEED");
  const uint32_t seed = env ? static_cast<uint32_t>(std::strtoul(env, nullptr, 10)) : 41;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const size_t n = 1500;
  std::vector<Vec3> p(n);
  std::vector<double> kmax(n);
  for (size_t i = 0; i < n; ++i) {
    // A noisy sphere: a surface, as scans are, with uneven density.
    const double z = 2 * u(rng) - 1, a = 6.283185307179586 * u(rng) * u(rng);
    const double rho = std::sqrt(1 - z * z) * (1 + 0.01 * u(rng));
    p[i] = {rho * std::cos(a), rho * std::sin(a), z};
    kmax[i] = 0.5 + 2 * u(rng);
  }
  for (double alpha : {1.0, 2.0}) {
    SubsampleOptions o;
    o.alpha = alpha;
    o.target_ratio = 0.1;
    o.min_density = false;
    auto r = Subsample(p, kmax, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_EQ(r->kept.size(), 150u);
    const double inv_sigma = 1.0 / r->sigma;
    const int k = FixedFracBits(n);
    const double scale = std::ldexp(1.0, k);
    std::vector<uint8_t> alive(n, 1);
    for (size_t t = 0; t < r->removal_order.size(); ++t) {
      const uint32_t m = r->removal_order[t];
      int64_t s = 0;
      uint32_t c = 0;
      for (size_t j = 0; j < n; ++j) {
        if (!alive[j]) continue;
        const double rr = std::sqrt(SquaredDistance(p[m], p[j])) * inv_sigma;
        if (!(rr < 1.0)) continue;
        s += PhiFixed(rr, scale);
        ++c;
      }
      const double cost =
          static_cast<double>(c) * (static_cast<double>(s) * std::ldexp(1.0, -k)) / (r->epsilon + kmax[m]);
      ASSERT_EQ(std::memcmp(&cost, &r->removal_cost[t], sizeof(double)), 0)
          << "alpha " << alpha << ", removal " << t << ": " << r->removal_cost[t] << " vs " << cost;
      alive[m] = 0;
    }
  }
}

}  // namespace
}  // namespace csrbf
