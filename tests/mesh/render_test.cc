// The renderer: a valid PNG of the requested size with the model in the
// middle and background at the corners.
#include <gtest/gtest.h>

#include "csrbf/mesh.h"
#include "tests/mesh/shapes_fit.h"
#include "tools/common/render.h"

namespace csrbf {
namespace {

uint32_t BigEndian32(const Bytes& b, size_t at) {
  return uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | b[at + 3];
}

TEST(Render, SphereFillsTheMiddleOnTheBackground) {
  auto s = testing_mesh::FitSphere(300, 0.6, 0.05);
  MeshOptions o;
  o.resolution = 24;
  auto mesh = ExtractMesh(s.f, s.points, o);
  ASSERT_TRUE(mesh.ok());
  tools::RenderOptions ro;
  ro.width = 120;
  ro.height = 90;
  auto image = tools::RenderMesh(*mesh, ro);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  ASSERT_EQ(image->rgb.size(), size_t(120 * 90 * 3));
  auto pixel = [&](int x, int y) {
    const uint8_t* p = &image->rgb[(size_t(y) * 120 + x) * 3];
    return std::array<uint8_t, 3>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(pixel(0, 0), tools::RenderBackground(0, 90));
  EXPECT_EQ(pixel(119, 89), tools::RenderBackground(89, 90));
  // The middle is the (bluish, shaded) sphere, not background.
  auto mid = pixel(60, 45);
  EXPECT_NE(mid, tools::RenderBackground(45, 90));
  EXPECT_GT(mid[2], mid[0]);
  // The sphere spans ~90% of the height: rows near the top and bottom edges
  // of the disc are covered on the center column.
  EXPECT_NE(pixel(60, 9), tools::RenderBackground(9, 90));
  EXPECT_EQ(pixel(60, 1), tools::RenderBackground(1, 90));

  auto png = tools::EncodePng(*image);
  ASSERT_TRUE(png.ok());
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ASSERT_GT(png->size(), 33u);
  EXPECT_TRUE(std::equal(sig, sig + 8, png->begin()));
  EXPECT_EQ(std::string(png->begin() + 12, png->begin() + 16), "IHDR");
  EXPECT_EQ(BigEndian32(*png, 16), 120u);
  EXPECT_EQ(BigEndian32(*png, 20), 90u);
  EXPECT_EQ((*png)[24], 8);  // bit depth
  EXPECT_EQ((*png)[25], 2);  // RGB
}

TEST(Render, RejectsEmptyMeshesAndBadSizes) {
  TriangleMesh empty;
  EXPECT_EQ(tools::RenderMesh(empty).status().code(), ErrorCode::kInvalidArgument);
  TriangleMesh one;
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  tools::RenderOptions ro;
  ro.width = 4;
  EXPECT_EQ(tools::RenderMesh(one, ro).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_TRUE(tools::RenderMeshPng(one).ok());
  one.triangles = {{0, 1, 7}};
  EXPECT_EQ(tools::RenderMesh(one).status().code(), ErrorCode::kInvalidArgument);
}

// Issue 14: large triangles drawn again and again cost pixel tests without
// end; the default bound is 64 per supersampled pixel plus 16 per triangle.
TEST(Render, LargeOverlappingTrianglesHitThePixelBound) {
  TriangleMesh big;
  big.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  big.triangles.assign(300, {0, 1, 3});  // each covers half the frame
  tools::RenderOptions ro;
  ro.width = ro.height = 64;
  auto capped = tools::RenderMesh(big, ro);
  ASSERT_FALSE(capped.ok());
  EXPECT_EQ(capped.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(capped.status().message().find("pixel tests"), std::string::npos);
  EXPECT_EQ(tools::DefaultRenderPixelTests(ro, 300), 64u * 128 * 128 + 16 * 300);
  big.triangles.resize(20);
  EXPECT_TRUE(tools::RenderMesh(big, ro).ok());
  ro.max_pixel_tests = 1000;  // an explicit bound wins
  EXPECT_EQ(tools::RenderMesh(big, ro).status().code(), ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace csrbf
