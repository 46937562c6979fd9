// Area-uniform sampling of a mesh: the share of samples per triangle follows
// its area, and within a triangle every equal-area part gets its share
// (chi-square at a fixed seed, so the test is deterministic).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/metric/surface_sampling.h"
#include "tests/codec/test_seed.h"

namespace csrbf::metric_internal {
namespace {

// Chi-square of observed counts against expected shares; with k - 1 degrees
// of freedom its mean is k - 1 and a value above k - 1 + 6 sqrt(2 (k - 1))
// has probability far below 1e-6.
void ExpectUniform(const std::vector<double>& observed, const std::vector<double>& share,
                   double n) {
  double chi2 = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    const double e = share[i] * n;
    chi2 += (observed[i] - e) * (observed[i] - e) / e;
  }
  const double dof = double(observed.size() - 1);
  EXPECT_LT(chi2, dof + 6 * std::sqrt(2 * dof)) << "chi-square " << chi2 << ", dof " << dof;
}

TEST(SampleByArea, TrianglesGetSamplesInProportionToTheirArea) {
  TriangleMesh m;
  // Areas 0.5, 1, 2.5 and 0 (a degenerate triangle never gets a sample).
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {5, 0, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 1, 4}};
  const uint64_t n = 200000;
  const std::vector<Vec3> s = SampleByArea(m, n, testing::TestSeed());
  ASSERT_EQ(s.size(), n);
  std::vector<double> counts(3, 0);
  for (const Vec3& p : s) {
    if (p.z == 0 && p.x + p.y <= 1 + 1e-12) {
      ++counts[0];
    } else if (p.x == 0 && p.y > 0) {
      ++counts[1];
    } else {
      ASSERT_EQ(p.y, 0);
      ASSERT_GT(p.z, 0);  // not on the degenerate triangle (z = 0, y = 0)
      ++counts[2];
    }
  }
  ExpectUniform(counts, {0.5 / 4, 1.0 / 4, 2.5 / 4}, double(n));
}

TEST(SampleByArea, UniformWithinATriangle) {
  // Split the triangle into 16 congruent sub-triangles (a 4x4 grid in
  // barycentric coordinates): each should get 1/16 of the samples.
  TriangleMesh m;
  const Vec3 a{0.3, -1, 2}, b{4, 0.5, 1}, c{-1, 2, 0};
  m.vertices = {a, b, c};
  m.triangles = {{0, 1, 2}};
  const uint64_t n = 160000;
  const std::vector<Vec3> s = SampleByArea(m, n, testing::TestSeed() + 7);
  // Barycentric coordinates from a least-squares 2x2 solve.
  const Vec3 e0 = b - a, e1 = c - a;
  const double a00 = Dot(e0, e0), a01 = Dot(e0, e1), a11 = Dot(e1, e1), det = a00 * a11 - a01 * a01;
  std::vector<double> counts(16, 0);
  for (const Vec3& p : s) {
    const double r0 = Dot(p - a, e0), r1 = Dot(p - a, e1);
    const double u = (a11 * r0 - a01 * r1) / det, v = (a00 * r1 - a01 * r0) / det;
    ASSERT_GE(u, -1e-9);
    ASSERT_GE(v, -1e-9);
    ASSERT_LE(u + v, 1 + 1e-9);
    const int i = std::min(3, int(u * 4)), j = std::min(3, int(v * 4));
    // Cell (i, j) of the grid (i + j <= 3) holds an upward sub-triangle
    // (fractional parts summing below 1) and, when i + j <= 2, a downward
    // one: 10 upward and 6 downward, numbered row by row.
    const bool up = (u * 4 - i) + (v * 4 - j) < 1;
    ASSERT_LE(i + j, up ? 3 : 2);
    const int index = up ? i * 4 - i * (i - 1) / 2 + j : 10 + i * 3 - i * (i - 1) / 2 + j;
    ++counts[index];
  }
  ExpectUniform(counts, std::vector<double>(16, 1.0 / 16), double(n));
}

TEST(SampleByArea, SameSeedSameSamplesAndNoAreaNoSamples) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_EQ(SampleByArea(m, 100, 5), SampleByArea(m, 100, 5));
  EXPECT_NE(SampleByArea(m, 100, 5), SampleByArea(m, 100, 6));
  m.triangles = {{0, 1, 1}};
  EXPECT_TRUE(SampleByArea(m, 100, 5).empty());
  EXPECT_TRUE(SampleByArea(TriangleMesh{}, 100, 5).empty());
}

}  // namespace
}  // namespace csrbf::metric_internal
