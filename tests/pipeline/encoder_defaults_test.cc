// The encoder's count when none is given (EncodeOptions::default_points),
// the selection subset of large inputs (selection_points), and the progress
// callback (stages in order, reports inside the long ones).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "codec/encode/pipeline.h"
#include "csrbf/encoder.h"

namespace csrbf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Torus about z (ring 1, tube 0.35), golden-ratio sampled, analytic normals.
void Torus(int count, std::vector<Vec3>* p, std::vector<Vec3>* n) {
  for (int i = 0; i < count; ++i) {
    const double gu = i * 0.6180339887498949, gv = i * 0.7548776662466927;
    const double u = 2 * kPi * (gu - std::floor(gu)), v = 2 * kPi * (gv - std::floor(gv));
    n->push_back({std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v)});
    const double rho = 1 + 0.35 * std::cos(v);
    p->push_back({rho * std::cos(u), rho * std::sin(u), 0.35 * std::sin(v)});
  }
}

TEST(EncoderDefaults, WithNoCountAtMostDefaultPointsAreKept) {
  std::vector<Vec3> p, n;
  Torus(6000, &p, &n);
  EncodeOptions o;
  EXPECT_EQ(o.default_points, 50000u) << "the documented default (README, --help)";
  EncodeReport all;
  ASSERT_TRUE(Encode(p, n, o, &all).ok());
  EXPECT_EQ(all.stop_reason, "all-points");
  EXPECT_EQ(all.kept_points, 6000u);
  o.default_points = 1500;
  EncodeReport capped;
  ASSERT_TRUE(Encode(p, n, o, &capped).ok());
  EXPECT_EQ(capped.stop_reason, "default");
  EXPECT_EQ(capped.kept_points, 1500u);
  // Exactly what asking for that count gives.
  EncodeOptions asked;
  asked.target_points = 1500;
  EncodeReport ra;
  auto a = Encode(p, n, asked, &ra);
  auto b = Encode(p, n, o, &capped);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  // A count given wins over the default; 0 keeps every point.
  o.target_points = 500;
  EncodeReport given;
  ASSERT_TRUE(Encode(p, n, o, &given).ok());
  EXPECT_EQ(given.kept_points, 500u);
  EXPECT_EQ(given.stop_reason, "target");
  EncodeOptions unlimited;
  unlimited.default_points = 0;
  EncodeReport ru;
  ASSERT_TRUE(Encode(p, n, unlimited, &ru).ok());
  EXPECT_EQ(ru.stop_reason, "all-points");
}

TEST(EncoderDefaults, UniformSubsetIsExactSortedAndSpread) {
  const auto s = encode_internal::UniformSubset(100000, 1234);
  ASSERT_EQ(s.size(), 1234u);
  EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
  EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end()) << "a repeated index";
  EXPECT_LT(s.back(), 100000u);
  // Uniform: each tenth of the range holds about a tenth (sd ~ 10.5).
  for (uint32_t d = 0; d < 10; ++d) {
    const auto in = std::count_if(s.begin(), s.end(),
                                  [&](uint32_t i) { return i / 10000 == d; });
    EXPECT_NEAR(double(in), 123.4, 50) << "decile " << d;
  }
  EXPECT_EQ(encode_internal::UniformSubset(100000, 1234), s) << "not deterministic";
  EXPECT_EQ(encode_internal::UniformSubset(10, 20).size(), 10u);
}

TEST(EncoderDefaults, SelectionSizeFollowsTheCount) {
  EncodeOptions o;
  using encode_internal::SelectionSize;
  EXPECT_EQ(SelectionSize(o, 2000000, 10), 200000u);
  EXPECT_EQ(SelectionSize(o, 2000000, 50000), 800000u);
  EXPECT_EQ(SelectionSize(o, 100000, 10), 100000u) << "never more than the input";
  EXPECT_EQ(SelectionSize(o, 2000000, 0), 2000000u) << "min_density sees every point";
  o.selection_points = 5000;
  EXPECT_EQ(SelectionSize(o, 2000000, 10), 5000u);
}

TEST(EncoderDefaults, SelectionSubsetKeepsInputIndicesAndTheCount) {
  std::vector<Vec3> p, n;
  Torus(8000, &p, &n);
  EncodeOptions o;
  o.target_points = 200;
  o.selection_points = 3000;
  EncodeReport r;
  auto file = Encode(p, n, o, &r);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(r.selection_points, 3000u);
  EXPECT_EQ(r.kept_points, 200u);
  EXPECT_EQ(r.input_points, 8000u);
  // The PSNR is measured against every input point and is sane.
  EXPECT_GT(r.psnr_db, 40.0);
  o.selection_points = 0;  // automatic: the whole (small) input
  EncodeReport whole;
  ASSERT_TRUE(Encode(p, n, o, &whole).ok());
  EXPECT_EQ(whole.selection_points, 8000u);
}

TEST(EncoderDefaults, ProgressComesInStageOrderAndInsideTheLongStages) {
  std::vector<Vec3> p, n;
  Torus(40000, &p, &n);
  std::vector<std::pair<std::string, double>> calls;
  EncodeOptions o;
  o.target_points = 2000;
  o.progress = [&](const char* stage, double f) { calls.emplace_back(stage, f); };
  ASSERT_TRUE(Encode(p, n, o, nullptr).ok());
  const std::vector<std::string> order = {"screening", "curvature",    "subsampling", "geometry",
                                          "fit",       "coefficients", "quality",     "done"};
  std::vector<std::string> stages;
  int curvature = 0, subsampling = 0;
  for (size_t i = 0; i < calls.size(); ++i) {
    if (stages.empty() || stages.back() != calls[i].first) stages.push_back(calls[i].first);
    if (i > 0) {
      EXPECT_GE(calls[i].second, calls[i - 1].second) << "at call " << i;
    }
    EXPECT_GE(calls[i].second, 0.0);
    EXPECT_LE(calls[i].second, 1.0);
    curvature += calls[i].first == "curvature";
    subsampling += calls[i].first == "subsampling";
  }
  EXPECT_EQ(stages, order);
  EXPECT_GT(curvature, 10) << "curvature reported only at its start";
  EXPECT_GT(subsampling, 1) << "subsampling reported only at its start";
  EXPECT_EQ(calls.back().second, 1.0);
}

}  // namespace
}  // namespace csrbf
