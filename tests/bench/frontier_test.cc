#include "tools/bench/frontier.h"

#include <gtest/gtest.h>

#include <cmath>

namespace csrbf::bench {
namespace {

TEST(Frontier, KeepsOnlyPointsNothingElseBeats) {
  const auto f = ParetoFrontier({{60, 1000}, {70, 4000}, {65, 5000}, {70, 3000}, {55, 1200},
                                 {80, 10000}, {NAN, 10}, {90, 0}});
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].psnr_db, 60);
  EXPECT_EQ(f[1].psnr_db, 70);
  EXPECT_EQ(f[1].bytes, 3000);
  EXPECT_EQ(f[2].psnr_db, 80);
}

TEST(Frontier, InterpolatesInLogBytes) {
  const std::vector<RatePoint> f = {{60, 1000}, {70, 4000}};
  const FrontierBytes mid = BytesAt(f, 65);
  EXPECT_EQ(mid.where, FrontierBytes::Where::kInside);
  EXPECT_NEAR(mid.bytes, 2000, 1e-9);  // the geometric mean
  EXPECT_NEAR(BytesAt(f, 60).bytes, 1000, 1e-9);
  EXPECT_NEAR(BytesAt(f, 70).bytes, 4000, 1e-9);
  const FrontierBytes below = BytesAt(f, 50);
  EXPECT_EQ(below.where, FrontierBytes::Where::kBelow);
  EXPECT_EQ(below.bytes, 1000);
  EXPECT_EQ(BytesAt(f, 75).where, FrontierBytes::Where::kAbove);
  EXPECT_EQ(BytesAt({}, 60).where, FrontierBytes::Where::kEmpty);
  EXPECT_EQ(BytesAt(f, NAN).where, FrontierBytes::Where::kEmpty);
}

}  // namespace
}  // namespace csrbf::bench
