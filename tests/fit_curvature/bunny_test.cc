// The real model: curvature lands on the features, and the support-size
// calibration (median N_i at alpha = 1) holds. Skipped without the data.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/ply.h"
#include "csrbf/subsample.h"

namespace csrbf {
namespace {

struct Bunny {
  std::vector<Vec3> points, normals;
  std::vector<double> kmax;
};

const Bunny* LoadBunny() {
  static const Bunny* bunny = []() -> const Bunny* {
    auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
    if (!cloud.ok() || cloud->normals.size() != cloud->positions.size()) return nullptr;
    auto* b = new Bunny{cloud->positions, cloud->normals, {}};
    MpuOptions o;
    o.threads = 2;
    auto k = EstimateCurvatures(b->points, b->normals, o);
    if (!k.ok()) return nullptr;
    b->kmax = MaxAbsCurvatures(*k);
    return b;
  }();
  return bunny;
}

TEST(BunnyTest, HighCurvatureSitsOnTheEars) {
  const Bunny* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  std::vector<double> sorted = b->kmax;
  std::sort(sorted.begin(), sorted.end());
  // In metres; the independent estimate is "about 80 per metre".
  const double median = sorted[sorted.size() / 2];
  EXPECT_GT(median, 60.0);
  EXPECT_LT(median, 130.0);
  // The top 2% of max|k|: the ears (y > 0.15 m, above the head) hold 14% of
  // the points but a far larger share of the sharpest ones (measured 42%; the
  // rest is mostly the feet and the open scan boundary at the base).
  const double cut = sorted[sorted.size() - sorted.size() / 50];
  size_t top = 0, top_ears = 0, ears = 0;
  for (size_t i = 0; i < b->points.size(); ++i) {
    const bool ear = b->points[i].y > 0.15;
    ears += ear;
    if (b->kmax[i] >= cut) {
      ++top;
      top_ears += ear;
    }
  }
  const double share_all = static_cast<double>(ears) / b->points.size();
  const double share_top = static_cast<double>(top_ears) / top;
  EXPECT_GT(share_top, 2.5 * share_all) << share_top << " vs " << share_all;
}

TEST(BunnyTest, SupportSizeCalibration) {
  const Bunny* b = LoadBunny();
  if (!b) GTEST_SKIP() << "bunny.ply not available";
  // algorithms.md §3.4: at alpha = 1 the median N_i is 10 to 20 (measured 17),
  // and the minimal-density count scales about as 1 / alpha^2.
  size_t minimal[2];
  for (int a = 0; a < 2; ++a) {
    SubsampleOptions o;
    o.alpha = a == 0 ? 1.0 : 2.0;
    auto r = Subsample(b->points, b->kmax, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->stop_reason, SubsampleResult::StopReason::kMinimalDensity);
    if (a == 0) {
      EXPECT_GE(r->median_initial_count, 10u);
      EXPECT_LE(r->median_initial_count, 20u);
    }
    minimal[a] = r->kept.size();
  }
  const double ratio = static_cast<double>(minimal[0]) / minimal[1];
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

}  // namespace
}  // namespace csrbf
