// The generated shapes have the traits builtin_shapes.h promises: closed,
// oriented, manifold meshes (open: one boundary loop), the stated point
// counts, density and thickness, noise and offset.
#include "tools/common/builtin_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "csrbf/mesh.h"
#include "csrbf/normals.h"

namespace csrbf::tools {
namespace {

MeshTopology Topology(const InputCloud& c) {
  TriangleMesh m;
  m.vertices = c.positions;
  m.triangles = c.triangles;
  auto t = AnalyzeMesh(m);
  EXPECT_TRUE(t.ok());
  return t.ok() ? *t : MeshTopology{};
}

TEST(BuiltinShapes, MeshShapesAreOrientedManifoldsNearTheirSize) {
  for (const std::string name : {"adaptive", "thin", "cad", "noisy", "open", "far"}) {
    SCOPED_TRACE(name);
    auto c = GenerateShape(name, 8000);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    EXPECT_EQ(c->normals.size(), c->positions.size());
    EXPECT_GT(c->positions.size(), 6000u);
    EXPECT_LT(c->positions.size(), 11000u);
    const MeshTopology t = Topology(*c);
    EXPECT_EQ(t.components, 1u);
    EXPECT_EQ(t.nonmanifold_edges, 0u);
    EXPECT_EQ(t.misoriented_edges, 0u);
    EXPECT_EQ(t.unreferenced_vertices, 0u);
    if (name == "open") {
      EXPECT_GT(t.boundary_edges, 0u);
      EXPECT_EQ(t.euler_characteristic, 1);  // a disc
    } else {
      EXPECT_EQ(t.boundary_edges, 0u);
      EXPECT_EQ(t.euler_characteristic, name == "noisy" || name == "far" ? 0 : 2);
      EXPECT_GT(SignedVolume(c->positions, c->triangles), 0);  // wound outward
    }
    for (const Vec3& n : c->normals) ASSERT_NEAR(Norm(n), 1.0, 1e-9);
  }
}

TEST(BuiltinShapes, CadVolumeIsBoxPlusCylinder) {
  auto c = GenerateShape("cad", 20000);
  ASSERT_TRUE(c.ok());
  // Flat faces and straight edges are exact; the cylinder is a polygon of
  // 4M sides, within 0.1% of its area.
  const double box = 2 * 2 * 0.8, cylinder = 3.14159265358979 * 0.25 * 0.7;
  EXPECT_NEAR(SignedVolume(c->positions, c->triangles), box + cylinder, 1e-3 * (box + cylinder));
}

// The distance from each pole to its nearest neighbour (the first ring) is
// the local spacing: 10x apart, so density 100:1.
TEST(BuiltinShapes, AdaptiveDensityVaries100To1) {
  auto c = GenerateShape("adaptive", 40000);
  ASSERT_TRUE(c.ok());
  auto by_z = [](const Vec3& a, const Vec3& b) { return a.z < b.z; };
  const Vec3 south = *std::min_element(c->positions.begin(), c->positions.end(), by_z);
  const Vec3 north = *std::max_element(c->positions.begin(), c->positions.end(), by_z);
  auto nearest = [&](const Vec3& p) {
    double best = 1e300;
    for (const Vec3& q : c->positions)
      if (SquaredDistance(p, q) > 0) best = std::min(best, SquaredDistance(p, q));
    return std::sqrt(best);
  };
  const double ratio = nearest(north) / nearest(south);
  EXPECT_GT(ratio, 9.0);
  EXPECT_LT(ratio, 11.0);
}

TEST(BuiltinShapes, ThinDiscIsThinnerThanItsSpacingWhenSubsampled) {
  auto c = GenerateShape("thin", 40000);
  ASSERT_TRUE(c.ok());
  double zmin = 1e9, zmax = -1e9;
  for (const Vec3& p : c->positions)
    if (std::hypot(p.x, p.y) > 0.5) {  // the disc, away from the stem
      zmin = std::min(zmin, p.z);
      zmax = std::max(zmax, p.z);
    }
  EXPECT_NEAR(zmax - zmin, 0.02, 1e-12);
}

TEST(BuiltinShapes, NoisyTorusHasTheStatedNoiseAndFarTorusTheOffset) {
  auto noisy = GenerateShape("noisy", 40000);
  auto far = GenerateShape("far", 40000);
  ASSERT_TRUE(noisy.ok() && far.ok());
  ASSERT_EQ(noisy->positions.size(), far->positions.size());
  double sum2 = 0;
  for (size_t i = 0; i < noisy->positions.size(); ++i) {
    const Vec3 clean = far->positions[i] - Vec3{1e6, 1e6, 1e6};
    sum2 += SquaredDistance(noisy->positions[i], clean);
    // The clean torus: distance r = 0.35 from the ring of radius 1 (its
    // profile is a 720-gon: up to r (1 - cos(pi / 720)) = 3.3e-6 inside).
    const double rho = std::hypot(clean.x, clean.y);
    ASSERT_NEAR(std::hypot(rho - 1.0, clean.z), 0.35, 4e-6);
  }
  EXPECT_NEAR(std::sqrt(sum2 / double(noisy->positions.size())), 0.004, 0.0002);
}

TEST(BuiltinShapes, UnknownNamesAndSizesAreRejected) {
  EXPECT_EQ(GenerateShape("cube").status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(GenerateShape("cad", 10).status().code(), ErrorCode::kInvalidArgument);
  auto viaLoad = LoadPointCloud("builtin:open");
  ASSERT_TRUE(viaLoad.ok());
  EXPECT_FALSE(viaLoad->triangles.empty());
  EXPECT_NE(std::string(BuiltinShapeNames()).find("builtin:far"), std::string::npos);
}

}  // namespace
}  // namespace csrbf::tools
