#include "csrbf/vec3.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace csrbf {
namespace {

TEST(BoundingBox, EmptySetIsTheOrigin) {
  const Box b = BoundingBox({});
  EXPECT_EQ(b.lo, Vec3{});
  EXPECT_EQ(b.hi, Vec3{});
}

TEST(BoundingBox, HoldsEveryPointAndTouchesTheExtremes) {
  const std::vector<Vec3> p = {{1, -2, 3}, {-4, 5, 0.5}, {2, 2, -7}, {0, 0, 0}};
  const Box b = BoundingBox(p);
  EXPECT_EQ(b.lo, (Vec3{-4, -2, -7}));
  EXPECT_EQ(b.hi, (Vec3{2, 5, 3}));
  const Box one = BoundingBox(std::span(p).first(1));
  EXPECT_EQ(one.lo, p[0]);
  EXPECT_EQ(one.hi, p[0]);
}

// The documented rule for NaN: after the first point it leaves the bounds
// unchanged (callers that need finite input check it themselves).
TEST(BoundingBox, NanAfterTheFirstPointLeavesTheBounds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> p = {{0, 0, 0}, {nan, 1, nan}, {-1, nan, 2}};
  const Box b = BoundingBox(p);
  EXPECT_EQ(b.lo, (Vec3{-1, 0, 0}));
  EXPECT_EQ(b.hi, (Vec3{0, 1, 2}));
}

}  // namespace
}  // namespace csrbf
