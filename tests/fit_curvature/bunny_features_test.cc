// Issue #4: the bunny's highest-curvature points (MPU curvature, the top 5%
// of max(|k1|, |k2|)) sit at the ears AND at the eyes. Skipped without the data.
//
// How the regions were found (bunny.ply coordinates, metres; +y up, the face
// towards -x, the head spanning x -0.095..-0.05, y 0.09..0.155, z -0.01..0.055,
// its mirror plane near z = 0.024): the triangle mesh of bunny.ply was
// rendered with Lambert shading from several azimuths, top-3% curvature
// triangles in red (a throwaway script, not part of the repository). On each
// side of the head, below the ear and behind the muzzle, sits a rounded bulge
// whose lower rim carries a cluster of high-curvature points; we take these
// as the eyes: centers (-0.081, 0.121, 0.049) on the +z side and
// (-0.081, 0.113, -0.001) on the -z side (the scan is not exactly symmetric),
// radius 8 mm. The ears are everything above y = 0.15 (above the skull).
//
// The test can fail: a point set whose top 5% were random would put 5% of
// each region's points in the top set; we require twice that at the ears and
// 1.5x at each eye (measured 2.2x ears, 2.0x and 1.7x eyes; random
// selections pass both eyes about 1% of the time).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

struct Region {
  const char* name;
  Vec3 center;
  double radius;  // < 0: the half-space y > center.y instead of a ball
};

TEST(BunnyFeaturesTest, TopCurvatureIncludesTheEarsAndTheEyes) {
  auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
  if (!cloud.ok() || cloud->normals.size() != cloud->positions.size())
    GTEST_SKIP() << "bunny.ply not available";
  MpuOptions o;
  o.threads = 2;
  auto k = EstimateCurvatures(cloud->positions, cloud->normals, o);
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  const std::vector<double> kmax = MaxAbsCurvatures(*k);
  std::vector<double> sorted = kmax;
  std::sort(sorted.begin(), sorted.end());
  const double top_fraction = 0.05;
  const double cut = sorted[sorted.size() - size_t(top_fraction * double(sorted.size()))];

  const Region regions[] = {{"ears", {0, 0.15, 0}, -1},
                            {"eye (+z side)", {-0.081, 0.121, 0.049}, 0.008},
                            {"eye (-z side)", {-0.081, 0.113, -0.001}, 0.008}};
  const double required[] = {2.0, 1.5, 1.5};
  for (size_t r = 0; r < std::size(regions); ++r) {
    const Region& g = regions[r];
    size_t inside = 0, top = 0;
    for (size_t i = 0; i < cloud->positions.size(); ++i) {
      const Vec3& p = cloud->positions[i];
      const bool in = g.radius < 0 ? p.y > g.center.y : Norm(p - g.center) < g.radius;
      if (!in) continue;
      ++inside;
      top += kmax[i] >= cut;
    }
    ASSERT_GT(inside, 50u) << g.name;  // the region is on the surface
    const double share = double(top) / double(inside);
    std::printf("%s: %zu points, %zu in the top 5%% (%.1fx the base rate)\n", g.name, inside, top,
                share / top_fraction);
    EXPECT_GE(share, required[r] * top_fraction) << g.name;
  }
}

}  // namespace
}  // namespace csrbf
