// Sampled analytic surfaces with known curvature, for the curvature and
// subsampling tests. Sampling is uniform in area (rejection on the torus), so
// the density is constant, as on a scan.
#ifndef CSRBF_TESTS_FIT_CURVATURE_SHAPES_H_
#define CSRBF_TESTS_FIT_CURVATURE_SHAPES_H_

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/vec3.h"

namespace csrbf::testing {

struct Shape {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
  std::vector<PrincipalCurvatures> curvatures;  // analytic, k1 >= k2
};

// CSRBF_SEED when set (printed), else `fallback`.
inline uint64_t TestSeed(uint64_t fallback) {
  const char* env = std::getenv("CSRBF_SEED");
  const uint64_t seed = env ? std::strtoull(env, nullptr, 10) : fallback;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  return seed;
}

inline constexpr double kPi = 3.14159265358979323846;

inline Shape Sphere(double radius, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Shape s;
  while (s.points.size() < n) {
    Vec3 v{g(rng), g(rng), g(rng)};
    const double len = Norm(v);
    if (len < 1e-9) continue;
    v = (1.0 / len) * v;
    s.points.push_back(radius * v);
    s.normals.push_back(v);
    s.curvatures.push_back({1.0 / radius, 1.0 / radius});
  }
  return s;
}

// Closed-form curvature: k = 1/R around, 0 along the axis (z).
inline Shape Cylinder(double radius, double length, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Shape s;
  for (size_t i = 0; i < n; ++i) {
    const double t = 2 * kPi * u(rng), z = (u(rng) - 0.5) * length;
    s.points.push_back({radius * std::cos(t), radius * std::sin(t), z});
    s.normals.push_back({std::cos(t), std::sin(t), 0});
    s.curvatures.push_back({1.0 / radius, 0});
  }
  return s;
}

// Torus about z with tube radius r around a circle of radius big_r.
inline Shape Torus(double big_r, double r, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Shape s;
  while (s.points.size() < n) {
    const double t = 2 * kPi * u(rng), p = 2 * kPi * u(rng);
    // Area element is proportional to (R + r cos p).
    if (u(rng) * (big_r + r) > big_r + r * std::cos(p)) continue;
    const double ring = big_r + r * std::cos(p);
    s.points.push_back({ring * std::cos(t), ring * std::sin(t), r * std::sin(p)});
    s.normals.push_back({std::cos(p) * std::cos(t), std::cos(p) * std::sin(t), std::sin(p)});
    const double ka = 1.0 / r, kb = std::cos(p) / ring;
    s.curvatures.push_back({std::max(ka, kb), std::min(ka, kb)});
  }
  return s;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_FIT_CURVATURE_SHAPES_H_
