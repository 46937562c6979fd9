// CSRBF fits of analytic shapes for the mesh tests: surface centers with
// their analytic normals, off-surface partners at +delta (offsurface.h), and
// coefficients from SolveCsrbf, as the encoder builds them.
#ifndef CSRBF_TESTS_MESH_SHAPES_FIT_H_
#define CSRBF_TESTS_MESH_SHAPES_FIT_H_

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"

namespace csrbf::testing_mesh {

struct FittedShape {
  std::vector<Vec3> points, normals;
  Implicit f;
};

inline FittedShape Fit(std::vector<Vec3> points, std::vector<Vec3> normals, double sigma,
                       double delta) {
  auto centers = BuildCenters(points, normals, delta);
  auto targets = BuildTargets(points.size(), delta);
  EXPECT_TRUE(centers.ok() && targets.ok());
  FitOptions fo;
  fo.sigma = sigma;
  auto lambda = SolveCsrbf(*centers, *targets, fo, nullptr);
  EXPECT_TRUE(lambda.ok()) << lambda.status().ToString();
  auto f = Implicit::Create(Kernel::kC2, sigma, *centers, *lambda);
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  return {std::move(points), std::move(normals), std::move(f).value()};
}

// n points on the unit sphere (Fibonacci spiral), normals outward.
inline FittedShape FitSphere(int n = 600, double sigma = 0.5, double delta = 0.05) {
  std::vector<Vec3> p, nr;
  const double golden = 3.14159265358979323846 * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = golden * i;
    p.push_back({r * std::cos(a), r * std::sin(a), z});
    nr.push_back(p.back());
  }
  return Fit(p, nr, sigma, delta);
}

// Torus around the z axis, radii R = 1 and r = 0.4, on a (u, v) grid.
inline FittedShape FitTorus(int nu = 64, int nv = 26, double sigma = 0.3, double delta = 0.03) {
  std::vector<Vec3> p, nr;
  const double kTau = 2 * 3.14159265358979323846, R = 1, r = 0.4;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      double u = kTau * i / nu, v = kTau * (j + 0.5 * (i & 1)) / nv;
      Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
      p.push_back({R * std::cos(u) + r * n.x, R * std::sin(u) + r * n.y, r * n.z});
      nr.push_back(n);
    }
  }
  return Fit(p, nr, sigma, delta);
}

}  // namespace csrbf::testing_mesh

#endif  // CSRBF_TESTS_MESH_SHAPES_FIT_H_
