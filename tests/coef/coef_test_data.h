// Synthetic coefficient arrays for the coef tests (spec §10).
//
// SyntheticCoefficients mimics what a C2 fit of the bunny gives (measured on
// tools/bench/coef_data.h output): log2|lambda| roughly normal with sd ~1.2
// around 2^-10, lambda_on < 0 < lambda_off for ~94% of points, partners weakly
// anti-correlated, mantissas noisy. AdversarialCoefficients covers the float
// corner cases.
#ifndef CSRBF_TESTS_COEF_COEF_TEST_DATA_H_
#define CSRBF_TESTS_COEF_COEF_TEST_DATA_H_

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "csrbf/offsurface.h"
#include "csrbf/vec3.h"

namespace csrbf::testing {

// Seed from CSRBF_SEED when set (printed), else `fallback`.
inline uint64_t TestSeed(uint64_t fallback) {
  if (const char* s = std::getenv("CSRBF_SEED")) {
    const uint64_t v = std::strtoull(s, nullptr, 0);
    std::printf("CSRBF_SEED=%llu\n", static_cast<unsigned long long>(v));
    return v;
  }
  return fallback;
}

// Surface points with normals and halvings, and the centers and targets of
// spec §5.3 built from them as BuildCenters and BuildTargets do, without
// their argument checks, so that a test can also hand the prediction a delta
// of 0 or halvings above 3. Geometry() refills them in place (spans over
// them stay valid while N does not change).
struct PointSet {
  std::vector<Vec3> positions, normals;
  std::vector<uint8_t> halvings;
  mutable std::vector<Vec3> centers;
  mutable std::vector<double> targets;
  CoefficientGeometry Geometry(double sigma, double delta, Kernel kernel = Kernel::kC2) const {
    const size_t n = positions.size();
    centers.resize(2 * n);
    targets.resize(2 * n);
    for (size_t i = 0; i < n; ++i) {
      const double s = std::ldexp(delta, -int(halvings[i]));
      centers[i] = positions[i];
      centers[n + i] = OffSurfaceCenter(positions[i], normals[i], s);
      targets[i] = 0;
      targets[n + i] = s;
    }
    return CoefficientGeometry(centers, targets, kernel, sigma);
  }
};

inline std::vector<float> SyntheticCoefficients(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> lambda(2 * n);
  for (size_t i = 0; i < n; ++i) {
    const double a = g(rng), b = -0.3 * a + 0.95 * g(rng);
    const double on = -std::exp2(-10.0 + 1.2 * a);
    const double off = std::exp2(-10.0 + 1.2 * b);
    lambda[i] = float(u(rng) < 0.05 ? -on : on);
    lambda[n + i] = float(u(rng) < 0.06 ? -off : off);
  }
  return lambda;
}

// Every exponent with both signs, denormals, +-0, extremes. Even length.
inline std::vector<float> AdversarialCoefficients() {
  std::vector<float> v;
  for (uint32_t e = 0; e < 255; ++e) {
    for (uint32_t sign = 0; sign < 2; ++sign) {
      v.push_back(std::bit_cast<float>(sign << 31 | e << 23 | (e * 2654435761u & 0x7FFFFF)));
    }
  }
  for (float f : {0.0f, -0.0f, FLT_MAX, -FLT_MAX, FLT_MIN, -FLT_MIN, FLT_TRUE_MIN,
                  -FLT_TRUE_MIN, std::bit_cast<float>(0x007FFFFFu),
                  std::bit_cast<float>(0x807FFFFFu), 1.0f, -1.0f}) {
    v.push_back(f);
  }
  return v;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_COEF_COEF_TEST_DATA_H_
