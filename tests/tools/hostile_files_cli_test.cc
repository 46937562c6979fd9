// The tools on hostile files (issue 14), forged in the test
// (tests/common/forged_file.h): csrbf-info lists every chunk, and
// csrbf-dec / csrbf-info stop at their work limits with a message that
// names the option raising them, instead of running for as long as the file
// wants.
#include <cmath>
#include <fstream>
#include <string>

#include "csrbf/ply.h"
#include "tests/common/forged_file.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

using HostileCli = Cli;

void WriteBytes(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// n points of a unit sphere as cells of a V = 12 grid over [-1, 1]^3, and a
// PLY of the same points (the "original" for --psnr, the queries for --eval).
testing::ForgeSpec Sphere(uint32_t n, double sigma, PointCloud* ply) {
  testing::ForgeSpec s;
  s.header = testing::ForgeHeader({-1, -1, -1}, {2, 2, 2}, sigma, 0.01);
  for (uint32_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), t = 2.39996323 * i;
    const Vec3 d{r * std::cos(t), r * std::sin(t), z};
    const Cell c{uint32_t(2047.5 + 2047 * d.x), uint32_t(2047.5 + 2047 * d.y),
                 uint32_t(2047.5 + 2047 * d.z)};
    if (!s.cells.empty() && s.cells.back() == c) continue;
    s.cells.push_back(c);
    s.normals.push_back(d);
    if (ply) ply->positions.push_back(d);
  }
  return s;
}

TEST_F(HostileCli, InfoListsEveryChunk) {
  testing::ForgeSpec s = Sphere(40, 0.5, nullptr);
  s.optional_chunks = 1100;
  WriteBytes(P("many.csrbf"), testing::ForgeFile(s));
  CmdResult j = Sh(Info() + " " + P("many.csrbf") + " --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.out.find("\"chunks\":1105"), std::string::npos) << j.out;
  for (const char* key : {"\"header\"", "\"positions\"", "\"normals\"", "\"coefficients\"",
                          "\"other\":{\"bytes\":0,\"bits_per_point\":0,\"crc_ok\":true,\"chunks\":1100}"})
    EXPECT_NE(j.out.find(key), std::string::npos) << key << " in " << j.out;
  CmdResult t = Sh(Info() + " " + P("many.csrbf"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("chunks:         1105"), std::string::npos);
  EXPECT_NE(t.out.find("COEF"), std::string::npos);  // listed after the 1,100
  EXPECT_GE(Lines(t.out), 1105);
}

TEST_F(HostileCli, DecHelpStatesTheWorkLimits) {
  CmdResult r = Sh(Dec() + " --help");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--work-limit"), std::string::npos);
  EXPECT_NE(r.out.find("262,144 R^2 center tests"), std::string::npos);
  // Issue 15: meshes can be open; the help no longer promises a closed one.
  EXPECT_EQ(r.out.find("a closed, consistently oriented"), std::string::npos);
  EXPECT_NE(r.out.find("open\n                      (boundary edges)"), std::string::npos);
  CmdResult info = Sh(Info() + " --help");
  ASSERT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("--work-limit"), std::string::npos);
}

// sigma larger than the model: every evaluation tests all 2N = 20,000
// centers, so 2,000 query points need 4e7 center tests (the default allows
// 16,384 per point) and a mesh at resolution 8 about 10^8 (the default
// allows 262,144 R^2 = 1.7e7).
TEST_F(HostileCli, HugeSigmaStopsMeshEvalAndPsnrAtTheirLimits) {
  PointCloud pts;
  WriteBytes(P("wide.csrbf"), testing::ForgeFile(Sphere(10000, 2.5, &pts)));
  pts.positions.resize(2000);
  auto ply = WritePly(pts);
  ASSERT_TRUE(ply.ok());
  WriteBytes(P("q.ply"), *ply);

  CmdResult mesh = Sh(Dec() + " " + P("wide.csrbf") + " --mesh " + P("m.obj") + " --resolution 8");
  EXPECT_EQ(mesh.exit_code, 1);
  EXPECT_NE(mesh.err.find("center tests"), std::string::npos) << mesh.err;
  EXPECT_NE(mesh.err.find("--work-limit"), std::string::npos) << mesh.err;
  EXPECT_FALSE(fs::exists(P("m.obj")));
  CmdResult raised = Sh(Dec() + " " + P("wide.csrbf") + " --mesh " + P("m.obj") +
                        " --resolution 8 --work-limit 256");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;

  CmdResult eval = Sh(Dec() + " " + P("wide.csrbf") + " --eval " + P("q.ply") + " -o " + P("v.ply"));
  EXPECT_EQ(eval.exit_code, 1);
  EXPECT_NE(eval.err.find("center tests"), std::string::npos) << eval.err;
  CmdResult eval8 = Sh(Dec() + " " + P("wide.csrbf") + " --eval " + P("q.ply") + " -o " +
                       P("v.ply") + " --work-limit 8");
  EXPECT_EQ(eval8.exit_code, 0) << eval8.err;

  CmdResult psnr = Sh(Info() + " " + P("wide.csrbf") + " --psnr " + P("q.ply"));
  EXPECT_EQ(psnr.exit_code, 1);
  EXPECT_NE(psnr.err.find("center tests"), std::string::npos) << psnr.err;
}

// Coefficients that cancel (delta = 5e-324 puts each partner on its center,
// lambda +1 and -1) leave rounding noise with sign changes everywhere: it
// gave 5.0 million triangles at resolution 128 from 9.8 KB. The triangle
// limit stops it with exit 1 and no output; a raised limit meshes it.
TEST_F(HostileCli, CancellingCoefficientsStopTheMesh) {
  testing::ForgeSpec s = Sphere(2000, 0.3, nullptr);
  s.header.delta = 5e-324;
  WriteBytes(P("noise.csrbf"), testing::ForgeFile(s));
  CmdResult mesh = Sh(Dec() + " " + P("noise.csrbf") + " --mesh " + P("n.ply") + " --resolution 48");
  EXPECT_EQ(mesh.exit_code, 1);
  EXPECT_NE(mesh.err.find("triangles"), std::string::npos) << mesh.err;
  EXPECT_NE(mesh.err.find("--work-limit"), std::string::npos) << mesh.err;
  EXPECT_FALSE(fs::exists(P("n.ply")));
  CmdResult raised = Sh(Dec() + " " + P("noise.csrbf") + " --mesh " + P("n.ply") +
                        " --resolution 24 --work-limit 64 -v");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
  EXPECT_TRUE(fs::exists(P("n.ply")));
}

// Every point in one place (a zero extent is valid): csrbf-info reports it
// and skips the support rule's kd-tree, which would test every pair.
TEST_F(HostileCli, InfoOnCoincidentPositions) {
  testing::ForgeSpec s;
  s.header = testing::ForgeHeader({1, 2, 3}, {0, 0, 0}, 1, 0.5);
  s.cells = testing::CubeCells(100000);
  WriteBytes(P("point.csrbf"), testing::ForgeFile(s));
  CmdResult r = Sh(Info() + " " + P("point.csrbf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("coincident"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace csrbf
