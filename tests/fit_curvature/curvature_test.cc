#include "csrbf/curvature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/fit_curvature/shapes.h"


namespace csrbf {
namespace {

using testing::Shape;

std::array<double, 9> Diag(double a, double b, double c) {
  return {a, 0, 0, 0, b, 0, 0, 0, c};
}

TEST(CurvaturesFromJetTest, SphereDistanceFunction) {
  // f = |x| - R at x = (0, 0, R): g = e_z, H = (I - e_z e_z^T) / R.
  const double r = 2.5;
  auto k = CurvaturesFromJet({0, 0, 1}, Diag(1 / r, 1 / r, 0));
  ASSERT_TRUE(k.ok());
  EXPECT_NEAR(k->k1, 1 / r, 1e-15);
  EXPECT_NEAR(k->k2, 1 / r, 1e-15);
}

TEST(CurvaturesFromJetTest, TorusAnalyticJet) {
  // f = (sqrt(x^2+y^2) - 3)^2 + z^2 - 1 (algorithms.md §2.7) at the outer
  // equator (4, 0, 0): g = (2, 0, 0), H = diag(2, 2 * 1 / 4, 2).
  auto outer = CurvaturesFromJet({2, 0, 0}, Diag(2, 0.5, 2));
  ASSERT_TRUE(outer.ok());
  EXPECT_NEAR(outer->k1, 1.0, 1e-14);
  EXPECT_NEAR(outer->k2, 0.25, 1e-14);
  // Inner equator (2, 0, 0): g = (-2, 0, 0), d2f/dy2 = 2 (rho - 3) / rho = -1.
  auto inner = CurvaturesFromJet({-2, 0, 0}, Diag(2, -1, 2));
  ASSERT_TRUE(inner.ok());
  EXPECT_NEAR(inner->k1, 1.0, 1e-14);
  EXPECT_NEAR(inner->k2, -0.5, 1e-14);
}

TEST(CurvaturesFromJetTest, RotatedEllipsoidMatchesClosedForm) {
  // f = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 at (a, 0, 0): curvatures a/b^2, a/c^2.
  // Rotate the frame so the normal is not along an axis.
  const double a = 2, b = 1, c = 0.5;
  const double ang = 0.7;
  const double cs = std::cos(ang), sn = std::sin(ang);
  // Rotation about z by ang, then about x by ang.
  const double rz[3][3] = {{cs, -sn, 0}, {sn, cs, 0}, {0, 0, 1}};
  const double rx[3][3] = {{1, 0, 0}, {0, cs, -sn}, {0, sn, cs}};
  double rot[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) rot[i][j] += rx[i][k] * rz[k][j];
  const double g0[3] = {2 / a, 0, 0};
  const double h0[3] = {2 / (a * a), 2 / (b * b), 2 / (c * c)};
  Vec3 g;
  std::array<double, 9> h{};
  for (int i = 0; i < 3; ++i) {
    double gi = 0;
    for (int k = 0; k < 3; ++k) gi += rot[i][k] * g0[k];
    g[i] = gi;
    for (int j = 0; j < 3; ++j) {
      double hij = 0;
      for (int k = 0; k < 3; ++k) hij += rot[i][k] * h0[k] * rot[j][k];
      h[3 * i + j] = hij;
    }
  }
  auto k = CurvaturesFromJet(g, h);
  ASSERT_TRUE(k.ok());
  EXPECT_NEAR(k->k1, a / (c * c), 1e-12);
  EXPECT_NEAR(k->k2, a / (b * b), 1e-12);
}

TEST(CurvaturesFromJetTest, RejectsZeroGradient) {
  EXPECT_EQ(CurvaturesFromJet({0, 0, 0}, Diag(1, 1, 1)).status().code(),
            ErrorCode::kNumericalFailure);
  EXPECT_FALSE(CurvaturesFromJet({0, 0, NAN}, Diag(1, 1, 1)).ok());
}

// Median relative error of k1 and k2 and the fraction of points within `tol`.
struct Accuracy {
  double median_rel_k1, median_rel_k2, frac_within;
};

Accuracy Compare(const Shape& s, const std::vector<PrincipalCurvatures>& k, double scale_ref,
                 double tol, const std::vector<bool>* mask = nullptr) {
  std::vector<double> e1, e2;
  size_t within = 0;
  for (size_t i = 0; i < k.size(); ++i) {
    if (mask && !(*mask)[i]) continue;
    const double d1 = std::abs(k[i].k1 - s.curvatures[i].k1) / scale_ref;
    const double d2 = std::abs(k[i].k2 - s.curvatures[i].k2) / scale_ref;
    e1.push_back(d1);
    e2.push_back(d2);
    within += (d1 <= tol && d2 <= tol);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {median(e1), median(e2), static_cast<double>(within) / e1.size()};
}

TEST(MpuCurvatureTest, SphereGivesOneOverR) {
  const double r = 0.8;
  const Shape s = testing::Sphere(r, 20000, testing::TestSeed(1));
  auto k = EstimateCurvatures(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  const Accuracy acc = Compare(s, *k, 1 / r, 0.02);
  EXPECT_LT(acc.median_rel_k1, 0.005);
  EXPECT_LT(acc.median_rel_k2, 0.005);
  EXPECT_GT(acc.frac_within, 0.95) << "fraction of points with both k within 2%";
}

TEST(MpuCurvatureTest, MpuValueAndGradientOnSphere) {
  const double r = 1.5;
  const Shape s = testing::Sphere(r, 20000, testing::TestSeed(2));
  auto mpu = MpuImplicit::Build(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(mpu.ok());
  // Off the data, f approximates the signed distance and grad f the normal.
  for (double off : {-0.02, 0.0, 0.02}) {
    for (const Vec3& n : {Vec3{1, 0, 0}, Vec3{0, 0.6, 0.8}, Vec3{-0.48, 0.6, -0.64}}) {
      const ImplicitJet jet = mpu->Evaluate((r + off) * n);
      EXPECT_NEAR(jet.value, off, 2e-3 * r) << off;
      EXPECT_NEAR(Dot(jet.gradient, n) / Norm(jet.gradient), 1.0, 1e-3);
    }
  }
  // Far away no leaf covers x.
  EXPECT_EQ(mpu->Evaluate({100, 0, 0}).value, 1e30);
}

TEST(MpuCurvatureTest, HessianMatchesFiniteDifferences) {
  const Shape s = testing::Torus(3, 1, 20000, testing::TestSeed(3));
  auto mpu = MpuImplicit::Build(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(mpu.ok());
  const double h = 1e-6;
  for (size_t i = 0; i < s.points.size(); i += 2000) {
    const Vec3 x = s.points[i] + 0.013 * s.normals[i];
    const ImplicitJet jet = mpu->Evaluate(x);
    for (int a = 0; a < 3; ++a) {
      Vec3 xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      const ImplicitJet jp = mpu->Evaluate(xp), jm = mpu->Evaluate(xm);
      EXPECT_NEAR((jp.value - jm.value) / (2 * h), jet.gradient[a], 1e-5);
      for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR((jp.gradient[b] - jm.gradient[b]) / (2 * h), jet.hessian[3 * a + b], 1e-3)
            << "point " << i << " entry " << a << b;
      }
    }
  }
}

TEST(MpuCurvatureTest, CylinderGivesOneOverRAndZero) {
  const double r = 1, len = 6;
  const Shape s = testing::Cylinder(r, len, 30000, testing::TestSeed(4));
  auto k = EstimateCurvatures(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(k.ok());
  std::vector<bool> interior(s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) interior[i] = std::abs(s.points[i].z) < 2.5;
  const Accuracy acc = Compare(s, *k, 1 / r, 0.02, &interior);
  EXPECT_LT(acc.median_rel_k1, 0.005);
  EXPECT_LT(acc.median_rel_k2, 0.005);
  EXPECT_GT(acc.frac_within, 0.95);
}

TEST(MpuCurvatureTest, TorusMatchesAnalytic) {
  const Shape s = testing::Torus(3, 1, 40000, testing::TestSeed(5));
  auto k = EstimateCurvatures(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(k.ok());
  // The tube (radius 1/11.5 of the diagonal) is the hardest case: the
  // partition-of-unity terms of the Hessian (algorithms.md §2.6) add about 1%.
  const Accuracy acc = Compare(s, *k, 1.0, 0.05);
  EXPECT_LT(acc.median_rel_k1, 0.015);
  EXPECT_LT(acc.median_rel_k2, 0.015);
  EXPECT_GT(acc.frac_within, 0.95) << "fraction with both k within 5% of 1/r";
}

TEST(MpuCurvatureTest, ScalingInputScalesCurvature) {
  Shape s = testing::Torus(3, 1, 10000, testing::TestSeed(6));
  auto k1 = EstimateCurvatures(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(k1.ok());
  for (Vec3& p : s.points) p = 1000.0 * p;
  auto k2 = EstimateCurvatures(s.points, s.normals, MpuOptions{});
  ASSERT_TRUE(k2.ok());
  for (size_t i = 0; i < s.points.size(); ++i) {
    EXPECT_NEAR((*k2)[i].k1 * 1000.0, (*k1)[i].k1, 1e-9 * std::abs((*k1)[i].k1) + 1e-9);
    EXPECT_NEAR((*k2)[i].k2 * 1000.0, (*k1)[i].k2, 1e-9 * std::abs((*k1)[i].k1) + 1e-9);
  }
}

TEST(MpuCurvatureTest, RejectsBadInput) {
  std::vector<Vec3> p(20, Vec3{1, 2, 3}), n(20, Vec3{0, 0, 1});
  EXPECT_EQ(MpuImplicit::Build(p, n, {}).status().code(), ErrorCode::kInvalidArgument);
  n.pop_back();
  EXPECT_EQ(MpuImplicit::Build(p, n, {}).status().code(), ErrorCode::kInvalidArgument);
  MpuOptions bad;
  bad.min_points = 3;
  const Shape s = testing::Sphere(1, 100, 7);
  EXPECT_EQ(MpuImplicit::Build(s.points, s.normals, bad).status().code(),
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace csrbf
