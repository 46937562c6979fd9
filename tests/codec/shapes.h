// Synthetic point sets with normals for the codec tests: points on a sphere
// and a torus, Fibonacci-spaced with a little jitter, so that tests do not
// depend on ../shared/data.
#ifndef CSRBF_TESTS_CODEC_SHAPES_H_
#define CSRBF_TESTS_CODEC_SHAPES_H_

#include <cmath>
#include <random>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::testing {

struct Oriented {
  std::vector<Vec3> points, normals;
};

inline Oriented Sphere(int n, uint64_t seed) {
  Oriented o;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-0.3, 0.3);
  const double ga = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (i + 0.5 + jit(rng)) * 2.0 / n;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double a = ga * i + jit(rng) * 0.1;
    Vec3 p{r * std::cos(a), r * std::sin(a), z};
    o.points.push_back(p);
    o.normals.push_back(p);
  }
  return o;
}

inline Oriented Torus(int n, uint64_t seed, double R = 1.0, double r = 0.35) {
  Oriented o;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  for (int i = 0; i < n; ++i) {
    const double a = u(rng), b = u(rng);
    const Vec3 c{R * std::cos(a), R * std::sin(a), 0};
    const Vec3 nrm{std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), std::sin(b)};
    o.points.push_back(c + r * nrm);
    o.normals.push_back(nrm);
  }
  return o;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_CODEC_SHAPES_H_
