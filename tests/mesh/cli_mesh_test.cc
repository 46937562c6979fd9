// csrbf-dec --mesh / --render run as a user runs them (paths from CMake).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "csrbf/mesh.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

namespace fs = std::filesystem;

int Sh(const std::string& cmd, std::string* err = nullptr) {
  fs::path err_file = fs::temp_directory_path() / ("csrbf_mesh_cli_err_" + std::to_string(getpid()));
  int st = std::system(("(" + cmd + ") >/dev/null 2>" + err_file.string()).c_str());
  if (err) {
    std::ifstream e(err_file);
    err->assign(std::istreambuf_iterator<char>(e), {});
  }
  fs::remove(err_file);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

Result<TriangleMesh> ReadObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status(ErrorCode::kIoError, "cannot open " + path);
  TriangleMesh m;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      Vec3 v;
      if (std::sscanf(line.c_str(), "v %lf %lf %lf", &v.x, &v.y, &v.z) != 3)
        return Status(ErrorCode::kCorrupt, line);
      m.vertices.push_back(v);
    } else if (line.rfind("f ", 0) == 0) {
      std::istringstream s(line.substr(2));
      std::array<uint32_t, 3> t;
      for (uint32_t& i : t) {
        std::string tok;
        s >> tok;
        unsigned long v = std::stoul(tok);  // "a" or "a//a"
        if (v == 0 || v > m.vertices.size()) return Status(ErrorCode::kCorrupt, line);
        i = uint32_t(v - 1);
      }
      m.triangles.push_back(t);
    }
  }
  return m;
}

class MeshCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("csrbf_mesh_cli_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    ASSERT_EQ(Sh(std::string(CSRBF_ENC) + " builtin:sphere -q -o " + P("s.csrbf") + " --points 600"),
              0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string P(const char* name) { return (*dir_ / name).string(); }
  static std::string Dec() { return CSRBF_DEC; }
  static fs::path* dir_;
};
fs::path* MeshCli::dir_ = nullptr;

TEST_F(MeshCli, ObjMeshOfASphereIsClosedWithEulerTwo) {
  std::string err;
  ASSERT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("s.obj") + " --resolution 64", &err), 0)
      << err;
  auto mesh = ReadObj(P("s.obj"));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  auto t = AnalyzeMesh(*mesh);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->closed_manifold());
  EXPECT_EQ(t->components, 1u);
  EXPECT_EQ(t->euler_characteristic, 2);
  for (const Vec3& v : mesh->vertices) ASSERT_NEAR(Norm(v), 1.0, 0.02);
}

TEST_F(MeshCli, PlyMeshAndRender) {
  std::string err;
  ASSERT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("s.ply") + " --resolution 24 --render " +
                   P("s.png"),
               &err),
            0)
      << err;
  PlyReadOptions ro;
  ro.keep_triangles = true;
  ro.compute_normals = false;
  auto pc = ReadPlyFile(P("s.ply"), ro);
  ASSERT_TRUE(pc.ok()) << pc.status().ToString();
  TriangleMesh m;
  m.vertices = pc->positions;
  m.triangles = pc->triangles;
  EXPECT_EQ(pc->normals.size(), pc->positions.size());
  auto t = AnalyzeMesh(m);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->closed_manifold());
  EXPECT_EQ(t->euler_characteristic, 2);

  std::ifstream png(P("s.png"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(png)), {});
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // IHDR: 800 x 800.
  EXPECT_EQ(uint8_t(bytes[18]), 800 >> 8);
  EXPECT_EQ(uint8_t(bytes[19]), 800 & 0xff);

  // --render alone extracts its own mesh.
  ASSERT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --render " + P("alone.png") + " --resolution 16", &err), 0) << err;
  EXPECT_TRUE(fs::exists(P("alone.png")));
}

TEST_F(MeshCli, UsageErrors) {
  std::string err;
  EXPECT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("x.stl"), &err), 2);
  EXPECT_NE(err.find(".obj"), std::string::npos) << err;
  EXPECT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("x.obj") + " --resolution 4", &err), 2);
  EXPECT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("x.obj") + " --resolution abc", &err),
            2);
  EXPECT_FALSE(fs::exists(P("x.obj")));
  // Refuses to overwrite without -f.
  { std::ofstream(P("keep.obj")) << "precious"; }
  EXPECT_EQ(Sh(Dec() + " " + P("s.csrbf") + " --mesh " + P("keep.obj"), &err), 1);
  std::ifstream in(P("keep.obj"));
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "precious");
}

}  // namespace
}  // namespace csrbf
