#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tools/bench/bench_model.h"
#include "tools/bench/mesh_decimate.h"
#include "tools/bench/subprocess.h"

namespace csrbf::bench {
namespace {

TEST(Helpers, MedianOddEvenEmpty) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(Helpers, RandomSubsetIsSortedDistinctAndDeterministic) {
  const auto a = RandomSubset(1000, 100, 7);
  EXPECT_EQ(a, RandomSubset(1000, 100, 7));
  EXPECT_NE(a, RandomSubset(1000, 100, 8));
  ASSERT_EQ(a.size(), 100u);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(std::adjacent_find(a.begin(), a.end()), a.end());
  EXPECT_LT(a.back(), 1000u);
  EXPECT_EQ(RandomSubset(10, 50, 1).size(), 10u);
}

TEST(Helpers, GeneratedTorusLiesOnTheTorusWithUnitNormals) {
  std::vector<Vec3> p, n;
  GenerateTorus(2000, &p, &n);
  ASSERT_EQ(p.size(), 2000u);
  for (size_t i = 0; i < p.size(); ++i) {
    const double rho = std::sqrt(p[i].x * p[i].x + p[i].y * p[i].y);
    EXPECT_NEAR((rho - 1) * (rho - 1) + p[i].z * p[i].z, 0.35 * 0.35, 1e-12);
    EXPECT_NEAR(Norm(n[i]), 1, 1e-12);
  }
}

TEST(Helpers, LadderKeptSetsAreNestedAndSized) {
  std::vector<Vec3> p, n;
  GenerateTorus(1500, &p, &n);
  auto m = MakeModel("t", "generated", p, n);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  auto l = MakeLadder(*m, 1.0, 150);
  ASSERT_TRUE(l.ok()) << l.status().ToString();
  const auto small = KeptAt(*l, 150), mid = KeptAt(*l, 600), all = KeptAt(*l, 1500);
  EXPECT_EQ(small.size(), 150u);
  EXPECT_EQ(mid.size(), 600u);
  EXPECT_EQ(all.size(), 1500u);
  EXPECT_TRUE(std::includes(mid.begin(), mid.end(), small.begin(), small.end()));
  EXPECT_TRUE(std::includes(all.begin(), all.end(), mid.begin(), mid.end()));
}

TEST(Helpers, EncodeSubsetMeasuresAgainstAllPoints) {
  std::vector<Vec3> p, n;
  GenerateTorus(1500, &p, &n);
  auto m = MakeModel("t", "generated", p, n);
  ASSERT_TRUE(m.ok());
  auto l = MakeLadder(*m, 1.0, 500);
  ASSERT_TRUE(l.ok());
  // The interpolating fit for both: least squares (the default for a
  // subset) would fit the subset and the foreign points differently.
  EncodeOptions interpolating;
  interpolating.fit = FitMethod::kInterpolate;
  EncodeRow row = EncodeSubset(*m, KeptAt(*l, 500), interpolating);
  ASSERT_TRUE(row.ok) << row.error;
  EXPECT_EQ(row.report.points, 500u);
  EXPECT_GT(row.report.psnr_db, 40);
  // The file decodes to the same figure.
  auto q = MeasureFile(*m, row.file);
  ASSERT_TRUE(q.ok());
  EXPECT_NEAR(q->psnr_db, row.report.psnr_db, 1e-9);
  // Points that are not a subset go through EncodeForeign and get the same
  // measure against the original points.
  std::vector<Vec3> sp, sn;
  for (uint32_t i : KeptAt(*l, 500)) {
    sp.push_back(p[i]);
    sn.push_back(n[i]);
  }
  EncodeRow foreign = EncodeForeign(*m, sp, sn, interpolating);
  ASSERT_TRUE(foreign.ok) << foreign.error;
  EXPECT_NEAR(foreign.report.psnr_db, row.report.psnr_db, 1e-9);
}

TEST(Helpers, OrientedVertexNormalsFollowTheReference) {
  // A square in z = 0 made of two triangles wound clockwise seen from +z
  // (geometric normal -z); the reference says +z, so every normal flips.
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  const std::vector<std::array<uint32_t, 3>> t = {{0, 2, 1}, {0, 3, 2}};
  const std::vector<Vec3> ref = {{0.5, 0.5, 0}, {5, 5, 5}};
  const std::vector<Vec3> ref_n = {{0, 0, 1}, {1, 0, 0}};
  const auto n = OrientedVertexNormals(v, t, ref, ref_n);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(n[size_t(i)].z, 1, 1e-12);
  // The unreferenced vertex takes its nearest reference normal.
  EXPECT_NEAR(n[4].x, 1, 1e-12);
}

TEST(Helpers, RunProcessReportsExitCodeAndOutput) {
  auto r = RunProcess({"sh", "-c", "echo hello; exit 3"}, true);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->exit_code, 3);
  EXPECT_EQ(r->output, "hello\n");
  EXPECT_GT(r->max_rss_kb, 0);
  EXPECT_FALSE(RunProcess({"no-such-program-xyz"}, false).ok());
}

}  // namespace
}  // namespace csrbf::bench
