// The shared real models load with the right counts and sensible normals.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "csrbf/ply.h"

namespace csrbf {
namespace {

std::string DataPath(const char* name) { return std::string(CSRBF_SHARED_DATA_DIR) + "/" + name; }

// Fraction of normals pointing away from the centroid: near 1 for an outward
// oriented, roughly star-shaped closed model.
double OutwardFraction(const PointCloud& c) {
  Vec3 m{0, 0, 0};
  for (const Vec3& p : c.positions) m = m + p;
  m = (1.0 / c.positions.size()) * m;
  size_t out = 0;
  for (size_t i = 0; i < c.positions.size(); ++i) out += Dot(c.positions[i] - m, c.normals[i]) > 0;
  return static_cast<double>(out) / c.positions.size();
}

TEST(PlyDataTest, BunnyLoadsWithFaceNormals) {
  const std::string path = DataPath("bunny.ply");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  PlyReadOptions opt;
  opt.keep_triangles = true;
  auto c = ReadPlyFile(path, opt);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->positions.size(), 35947u);
  ASSERT_EQ(c->normals.size(), 35947u);
  EXPECT_EQ(c->normal_source, NormalSource::kFromFaces);
  EXPECT_EQ(c->triangles.size(), 69451u);
  EXPECT_EQ(c->normals_patched, 35947u - 34834u);  // vertices no face references
  EXPECT_TRUE(c->normals_flipped);                 // bun_zipper is wound inward
  ASSERT_EQ(c->extra.size(), 2u);
  EXPECT_EQ(c->extra[0].name, "confidence");
  EXPECT_EQ(c->extra[1].name, "intensity");
  EXPECT_FLOAT_EQ(c->extra[0].values[0], 0.850855f);
  EXPECT_FLOAT_EQ(c->positions[0].x, -0.0378297f);
  for (const Vec3& n : c->normals) ASSERT_NEAR(Norm(n), 1.0, 1e-12);
  EXPECT_GT(OutwardFraction(*c), 0.85);
  std::printf("bunny: %zu patched normals, outward fraction %.3f\n", c->normals_patched,
              OutwardFraction(*c));
}

TEST(PlyDataTest, IgeaLoadsWithStripNormals) {
  const std::string path = DataPath("igea.ply");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  auto c = ReadPlyFile(path);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->positions.size(), 134345u);
  ASSERT_EQ(c->normals.size(), 134345u);
  EXPECT_EQ(c->normal_source, NormalSource::kFromFaces);
  EXPECT_TRUE(c->extra.empty());
  for (const Vec3& n : c->normals) ASSERT_NEAR(Norm(n), 1.0, 1e-12);
  std::printf("igea: %zu patched normals, outward fraction %.3f\n", c->normals_patched,
              OutwardFraction(*c));
  EXPECT_FALSE(c->normals_flipped);
  EXPECT_GT(OutwardFraction(*c), 0.8);
}

}  // namespace
}  // namespace csrbf
