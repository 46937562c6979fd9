// Analytic test shapes generated in code.
#ifndef CSRBF_TESTS_FIT_CORE_SHAPES_H_
#define CSRBF_TESTS_FIT_CORE_SHAPES_H_

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::testing {

struct Oriented {
  std::vector<Vec3> positions, normals;
};

// Fibonacci points on a sphere: near-uniform, outward unit normals.
inline Oriented FibonacciSphere(size_t n, double radius, Vec3 center = {0, 0, 0}) {
  Oriented s;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double rr = std::sqrt(1.0 - y * y);
    const double th = golden * static_cast<double>(i);
    const Vec3 u{rr * std::cos(th), y, rr * std::sin(th)};
    s.normals.push_back(u);
    s.positions.push_back(center + radius * u);
  }
  return s;
}

// Torus around the z axis (major R, minor r) on a jittered grid.
inline Oriented Torus(size_t nu, size_t nv, double major, double minor, uint32_t seed = 1) {
  Oriented s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (size_t i = 0; i < nu; ++i) {
    for (size_t j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * (i + jitter(rng)) / nu;
      const double v = 2 * M_PI * (j + jitter(rng)) / nv;
      const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
      const Vec3 ring{major * std::cos(u), major * std::sin(u), 0};
      s.positions.push_back(ring + minor * n);
      s.normals.push_back(n);
    }
  }
  return s;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_FIT_CORE_SHAPES_H_
