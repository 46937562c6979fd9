// Point-to-triangle distance and the nearest-primitive hierarchy against
// brute force on small random meshes, with every Voronoi region of a
// triangle (3 vertices, 3 edges, the face) hit and checked.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "fit/metric/box_tree.h"
#include "fit/metric/surface_sampling.h"
#include "fit/metric/triangle_distance.h"
#include "tests/codec/test_seed.h"

namespace csrbf::metric_internal {
namespace {

enum Region { kVertex, kEdge, kFace };

struct Reference {
  double d2;
  Region region;
};

// Brute force, written differently from the Voronoi classification: the
// plane projection when it falls inside (barycentric coordinates from a
// 2x2 solve), and the clamped projection on each edge line.
Reference BruteForce(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Reference best{INFINITY, kVertex};
  const Vec3 e0 = b - a, e1 = c - a, w = p - a;
  const double a00 = Dot(e0, e0), a01 = Dot(e0, e1), a11 = Dot(e1, e1);
  const double det = a00 * a11 - a01 * a01;
  if (det > 1e-12 * a00 * a11) {
    const double r0 = Dot(w, e0), r1 = Dot(w, e1);
    const double u = (a11 * r0 - a01 * r1) / det, v = (a00 * r1 - a01 * r0) / det;
    if (u >= 0 && v >= 0 && u + v <= 1) best = {SquaredDistance(p, a + u * e0 + v * e1), kFace};
  }
  const Vec3 ends[3][2] = {{a, b}, {b, c}, {c, a}};
  for (const auto& e : ends) {
    const Vec3 d = e[1] - e[0];
    const double t = Dot(p - e[0], d) / Dot(d, d);
    const double tc = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double d2 = SquaredDistance(p, e[0] + tc * d);
    if (d2 < best.d2) best = {d2, tc == t ? kEdge : kVertex};
  }
  return best;
}

Vec3 RandomPoint(SplitMix64& rng, double scale) {
  return {scale * (2 * rng.Uniform() - 1), scale * (2 * rng.Uniform() - 1),
          scale * (2 * rng.Uniform() - 1)};
}

TEST(TriangleDistance, MatchesBruteForceInEveryVoronoiRegion) {
  SplitMix64 rng(testing::TestSeed());
  int hits[3] = {0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 a = RandomPoint(rng, 1), b = RandomPoint(rng, 1), c = RandomPoint(rng, 1);
    // Half the queries anywhere around, half over the triangle's plane near
    // it (barycentric -0.5..1.5 plus a normal offset), so that every region
    // gets many.
    Vec3 p = RandomPoint(rng, 2);
    if (trial % 2) {
      const Vec3 n = Cross(b - a, c - a);
      p = a + (2 * rng.Uniform() - 0.5) * (b - a) + (2 * rng.Uniform() - 0.5) * (c - a) +
          ((2 * rng.Uniform() - 1) / std::max(1e-9, Norm(n))) * n;
    }
    const Reference ref = BruteForce(p, a, b, c);
    const Vec3 q = ClosestPointOnTriangle(p, a, b, c);
    ASSERT_NEAR(SquaredDistance(p, q), ref.d2, 1e-12 * (1 + ref.d2)) << "trial " << trial;
    // The returned point lies on the triangle: its distance to it is zero.
    ASSERT_LT(BruteForce(q, a, b, c).d2, 1e-20) << "trial " << trial;
    ++hits[ref.region];
  }
  EXPECT_GT(hits[kVertex], 1000);
  EXPECT_GT(hits[kEdge], 1000);
  EXPECT_GT(hits[kFace], 1000);
}

TEST(TriangleDistance, ExactInEachRegionOfAKnownTriangle) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  // Face: straight above.
  EXPECT_EQ(ClosestPointOnTriangle({0.25, 0.25, 2}, a, b, c), (Vec3{0.25, 0.25, 0}));
  // Vertices.
  EXPECT_EQ(ClosestPointOnTriangle({-1, -1, 1}, a, b, c), a);
  EXPECT_EQ(ClosestPointOnTriangle({3, -1, 0}, a, b, c), b);
  EXPECT_EQ(ClosestPointOnTriangle({-1, 3, 0}, a, b, c), c);
  // Edges ab, ca and bc.
  EXPECT_EQ(ClosestPointOnTriangle({0.5, -2, 1}, a, b, c), (Vec3{0.5, 0, 0}));
  EXPECT_EQ(ClosestPointOnTriangle({-2, 0.5, -1}, a, b, c), (Vec3{0, 0.5, 0}));
  const Vec3 q = ClosestPointOnTriangle({1, 1, 0}, a, b, c);
  EXPECT_NEAR(q.x, 0.5, 1e-15);
  EXPECT_NEAR(q.y, 0.5, 1e-15);
}

TEST(TriangleDistance, DegenerateTrianglesAreTheirEdges) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};  // collinear
  EXPECT_DOUBLE_EQ(SquaredDistanceToTriangle({1.5, 1, 0}, a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(SquaredDistanceToTriangle({3, 0, 0}, a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(SquaredDistanceToTriangle({0, 2, 0}, a, a, a), 4.0);  // a point
}

// Random small meshes (triangles sharing vertices, so edges and vertices
// are shared features as in a real mesh): the hierarchy's nearest triangle
// is at the brute-force nearest distance.
TEST(BoxTree, NearestTriangleMatchesBruteForceOnRandomMeshes) {
  SplitMix64 rng(testing::TestSeed() + 1);
  for (int mesh = 0; mesh < 30; ++mesh) {
    const int nv = 8 + mesh * 3, nt = 1 + mesh * 7;
    std::vector<Vec3> v(nv);
    for (Vec3& x : v) x = RandomPoint(rng, 1);
    std::vector<std::array<uint32_t, 3>> t(nt);
    for (auto& tri : t)
      for (uint32_t& k : tri) k = uint32_t(rng.Next() % nv);
    std::vector<Box> boxes(nt);
    for (int k = 0; k < nt; ++k) {
      const Vec3 corners[3] = {v[t[k][0]], v[t[k][1]], v[t[k][2]]};
      boxes[k] = BoundingBox(corners);
    }
    const BoxTree tree(boxes);
    for (int q = 0; q < 200; ++q) {
      const Vec3 p = RandomPoint(rng, 1.5);
      double brute = INFINITY;
      for (const auto& tri : t) brute = std::min(brute, BruteForce(p, v[tri[0]], v[tri[1]], v[tri[2]]).d2);
      double best2 = INFINITY;
      const uint32_t k = tree.Nearest(
          p, [&](uint32_t i) { return SquaredDistanceToTriangle(p, v[t[i][0]], v[t[i][1]], v[t[i][2]]); },
          &best2);
      ASSERT_NE(k, BoxTree::kNone);
      ASSERT_NEAR(best2, brute, 1e-12 * (1 + brute)) << "mesh " << mesh << " query " << q;
    }
  }
}

TEST(BoxTree, EmptyFindsNothingAndBoundIsRespected) {
  const BoxTree empty;
  double best2 = INFINITY;
  EXPECT_EQ(empty.Nearest({0, 0, 0}, [](uint32_t) { return 0.0; }, &best2), BoxTree::kNone);
  std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}};
  std::vector<Box> boxes;
  for (const Vec3& p : pts) boxes.push_back({p, p});
  const BoxTree tree(boxes);
  const Vec3 q{4, 0, 0};
  auto d2 = [&](uint32_t i) { return SquaredDistance(q, pts[i]); };
  best2 = 0.5;  // nothing within sqrt(0.5)
  EXPECT_EQ(tree.Nearest(q, d2, &best2), BoxTree::kNone);
  EXPECT_EQ(best2, 0.5);
  best2 = INFINITY;
  EXPECT_EQ(tree.Nearest(q, d2, &best2), 2u);
  EXPECT_EQ(best2, 1.0);
}

}  // namespace
}  // namespace csrbf::metric_internal
