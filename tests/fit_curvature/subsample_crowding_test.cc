// Decrowding (SubsampleOptions::crowded_neighbours): runs whose neighbour
// lists are not crowded are the paper's run bit for bit, on every shared
// model at the encoder's settings; the generated adaptive blob (density
// 1..100) is crowded and is decrowded, and still meets its target with
// every kept point an input point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/ply.h"
#include "csrbf/subsample.h"
#include "tests/fit_curvature/same_run.h"
#include "tools/common/adaptive_blob.h"

namespace csrbf {
namespace {

struct Model {
  std::vector<Vec3> points;
  std::vector<double> kmax;
};

Model WithCurvature(std::vector<Vec3> points, const std::vector<Vec3>& normals) {
  MpuOptions o;
  o.threads = 2;
  auto k = EstimateCurvatures(points, normals, o);
  EXPECT_TRUE(k.ok()) << k.status().ToString();
  Model m{std::move(points), {}};
  if (k.ok()) m.kmax = MaxAbsCurvatures(*k);
  return m;
}

// The encoder's subsampling settings (codec/encode/selection.cc).
SubsampleOptions EncoderOptions(uint32_t target) {
  SubsampleOptions o;
  o.target_points = target;
  o.min_density = true;
  o.meet_target = true;
  return o;
}

using testing::ExpectSameRun;

// Every shared model at 2k / 5k / 10k points (those below its size) and at
// 10%, with the paper's cost and with the density-weighted cost: the
// default (decrowding on) gives exactly the run without decrowding.
TEST(SubsampleCrowding, SharedModelsAreUnchangedBitForBit) {
  int models = 0;
  for (const char* name : {"bunny", "igea", "beetle-alt", "alligator", "cow", "spot", "teapot"}) {
    auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/" + name + ".ply");
    if (!cloud.ok() || cloud->normals.size() != cloud->positions.size()) continue;
    ++models;
    const Model m = WithCurvature(cloud->positions, cloud->normals);
    ASSERT_EQ(m.kmax.size(), m.points.size()) << name;
    const uint32_t n = static_cast<uint32_t>(m.points.size());
    for (uint32_t target : {2000u, 5000u, 10000u, (n + 9) / 10}) {
      if (target >= n) continue;
      for (double exponent : {0.0, 0.5}) {
        SubsampleOptions on = EncoderOptions(target);
        on.density_exponent = exponent;
        SubsampleOptions off = on;
        off.crowded_neighbours = 0;
        auto a = Subsample(m.points, m.kmax, on);
        auto b = Subsample(m.points, m.kmax, off);
        ASSERT_TRUE(a.ok() && b.ok()) << name;
        ExpectSameRun(*a, *b,
                      std::string(name) + " at " + std::to_string(target) + ", exponent " +
                          std::to_string(exponent));
      }
    }
  }
  if (models == 0) GTEST_SKIP() << "no model in " << CSRBF_SHARED_DATA_DIR;
}

TEST(SubsampleCrowding, AdaptiveBlobIsDecrowdedAndMeetsItsTarget) {
  shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(30000);
  const Model m = WithCurvature(blob.positions, blob.normals);
  ASSERT_EQ(m.kmax.size(), m.points.size());
  const uint32_t n = static_cast<uint32_t>(m.points.size());
  const uint32_t target = (n + 9) / 10;
  auto fast = Subsample(m.points, m.kmax, EncoderOptions(target));
  SubsampleOptions exact_options = EncoderOptions(target);
  exact_options.crowded_neighbours = 0;
  auto exact = Subsample(m.points, m.kmax, exact_options);
  ASSERT_TRUE(fast.ok() && exact.ok());
  // Decrowded: the removals before the run at sigma are the decrowding
  // levels', and most removals are theirs (the dense half goes there).
  EXPECT_GT(fast->second_level_begin, (n - target) / 3);
  EXPECT_LT(fast->second_level_begin, fast->removal_order.size());
  EXPECT_EQ(exact->second_level_begin, exact->removal_order.size());  // one level
  EXPECT_NE(fast->kept, exact->kept);
  // Still a partition of the input into kept and removed, at the target.
  EXPECT_EQ(fast->kept.size(), target);
  std::vector<uint32_t> all = fast->kept;
  all.insert(all.end(), fast->removal_order.begin(), fast->removal_order.end());
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), n);
  for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(all[i], i);
  // Within each level costs fall (the decrowding levels and the run at
  // sigma each restart from their own sums).
  for (size_t t = fast->second_level_begin + 1; t < fast->removal_order.size(); ++t) {
    ASSERT_LE(fast->removal_cost[t], fast->removal_cost[t - 1]) << t;
  }
  // Deterministic.
  auto again = Subsample(m.points, m.kmax, EncoderOptions(target));
  ASSERT_TRUE(again.ok());
  ExpectSameRun(*fast, *again, "adaptive blob, twice");
}

TEST(SubsampleCrowding, RejectsABadDensityExponent) {
  const shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(200);
  const std::vector<double> k(blob.positions.size(), 1.0);
  for (double e : {-0.5, 4.5, std::numeric_limits<double>::quiet_NaN()}) {
    SubsampleOptions o;
    o.target_points = 50;
    o.density_exponent = e;
    auto r = Subsample(blob.positions, k, o);
    ASSERT_FALSE(r.ok()) << e;
    EXPECT_EQ(r.status().code(), ErrorCode::kInvalidArgument);
  }
}

}  // namespace
}  // namespace csrbf
