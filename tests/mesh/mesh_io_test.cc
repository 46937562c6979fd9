// AnalyzeMesh on hand-built meshes, and the OBJ / PLY writers read back.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "csrbf/mesh.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

TriangleMesh Tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(AnalyzeMesh, Tetrahedron) {
  auto t = AnalyzeMesh(Tetrahedron());
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->closed_manifold());
  EXPECT_EQ(t->vertices, 4u);
  EXPECT_EQ(t->edges, 6u);
  EXPECT_EQ(t->euler_characteristic, 2);
  EXPECT_EQ(t->components, 1u);
}

TEST(AnalyzeMesh, FindsBoundaryMisorientationNonManifoldAndBadIndices) {
  TriangleMesh m = Tetrahedron();
  m.triangles.pop_back();
  auto t = AnalyzeMesh(m);
  EXPECT_EQ(t->boundary_edges, 3u);
  EXPECT_FALSE(t->closed_manifold());

  m = Tetrahedron();
  std::swap(m.triangles[3][0], m.triangles[3][1]);
  t = AnalyzeMesh(m);
  EXPECT_EQ(t->misoriented_edges, 3u);
  EXPECT_FALSE(t->closed_manifold());

  m = Tetrahedron();
  m.vertices.push_back({1, 1, 1});
  m.triangles.push_back({1, 2, 4});  // a third triangle on edge 1-2
  t = AnalyzeMesh(m);
  EXPECT_EQ(t->nonmanifold_edges, 1u);

  m = Tetrahedron();
  m.vertices.push_back({5, 5, 5});
  m.triangles.push_back({4, 4, 1});
  t = AnalyzeMesh(m);
  EXPECT_EQ(t->degenerate_triangles, 1u);

  m = Tetrahedron();
  m.triangles.push_back({0, 1, 9});
  EXPECT_EQ(AnalyzeMesh(m).status().code(), ErrorCode::kInvalidArgument);
}

TEST(AnalyzeMesh, CountsComponents) {
  TriangleMesh m = Tetrahedron();
  TriangleMesh b = Tetrahedron();
  for (Vec3& v : b.vertices) m.vertices.push_back(v + Vec3{3, 0, 0});
  for (auto t : b.triangles) m.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  auto t = AnalyzeMesh(m);
  EXPECT_EQ(t->components, 2u);
  EXPECT_EQ(t->euler_characteristic, 4);
}

TEST(WriteMeshObj, WritesOneBasedFaces) {
  TriangleMesh m = Tetrahedron();
  auto obj = WriteMeshObj(m);
  ASSERT_TRUE(obj.ok());
  std::istringstream in(std::string(obj->begin(), obj->end()));
  std::string line;
  int v = 0, f = 0;
  std::vector<std::array<uint32_t, 3>> faces;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) {
      ++f;
      std::array<uint32_t, 3> t;
      std::sscanf(line.c_str(), "f %u %u %u", &t[0], &t[1], &t[2]);
      faces.push_back({t[0] - 1, t[1] - 1, t[2] - 1});
    }
  }
  EXPECT_EQ(v, 4);
  EXPECT_EQ(f, 4);
  EXPECT_EQ(faces, m.triangles);
  m.normals = {{1, 0, 0}};
  EXPECT_EQ(WriteMeshObj(m).status().code(), ErrorCode::kInvalidArgument);
}

TEST(WriteMeshPly, BinaryAndAsciiReadBack) {
  TriangleMesh m = Tetrahedron();
  m.normals = {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (bool ascii : {false, true}) {
    std::vector<std::string> comments = {"a test mesh"};
    auto bytes = WriteMeshPly(m, ascii, comments);
    ASSERT_TRUE(bytes.ok());
    PlyReadOptions ro;
    ro.keep_triangles = true;
    ro.compute_normals = false;
    auto pc = ReadPly(*bytes, ro);
    ASSERT_TRUE(pc.ok()) << pc.status().ToString();
    EXPECT_EQ(pc->positions, m.vertices);  // small integers: exact in float
    EXPECT_EQ(pc->normals, m.normals);
    EXPECT_EQ(pc->triangles, m.triangles);
    ASSERT_EQ(pc->comments.size(), 1u);
    EXPECT_EQ(pc->comments[0], "a test mesh");
  }
  std::vector<std::string> bad = {"two\nlines"};
  EXPECT_EQ(WriteMeshPly(m, true, bad).status().code(), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace csrbf
