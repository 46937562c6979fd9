// The tools as a user runs them: real binaries, real files, exit codes,
// stdout/stderr. Paths come from CMake (CSRBF_ENC/DEC/INFO).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "csrbf/decoder.h"
#include "csrbf/ply.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

TEST_F(Cli, HelpAndVersionExitZero) {
  for (const std::string& t : {Enc(), Dec(), Info()}) {
    CmdResult h = Sh(t + " --help");
    EXPECT_EQ(h.exit_code, 0) << t;
    EXPECT_NE(h.out.find("Usage:"), std::string::npos) << t;
    EXPECT_NE(h.out.find("Examples:"), std::string::npos) << t;
    CmdResult v = Sh(t + " --version");
    EXPECT_EQ(v.exit_code, 0) << t;
    // One line: tool, library version and the format it reads and writes.
    EXPECT_EQ(Lines(v.out), 1) << v.out;
    EXPECT_NE(v.out.find("csrbf-"), std::string::npos) << v.out;
    EXPECT_NE(v.out.find("(format 1.0)"), std::string::npos) << v.out;
  }
}

TEST_F(Cli, UsageErrorsExitTwoWithOneLine) {
  for (const std::string& cmd :
       {Enc() + " --bogus", Enc() + " builtin:sphere", Enc() + " x.ply -o y --points abc",
        Enc() + " x.ply -o y --kernel c3", Dec() + " --bogus", Dec() + " f.csrbf", Info()}) {
    CmdResult r = Sh(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << cmd << "\n" << r.err;
  }
}

TEST_F(Cli, MissingFilesExitOneWithOneLine) {
  for (const std::string& cmd : {Enc() + " " + P("nope.ply") + " -o " + P("o.csrbf"),
                                 Dec() + " " + P("nope.csrbf") + " -o " + P("o.ply"),
                                 Info() + " " + P("nope.csrbf")}) {
    CmdResult r = Sh(cmd);
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_EQ(Lines(r.err), 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(P("o.csrbf")));
  EXPECT_FALSE(fs::exists(P("o.ply")));
}

TEST_F(Cli, RoundTripThroughFiles) {
  CmdResult e = Sh(Enc() + " builtin:sphere -o " + P("s.csrbf") + " --points 800");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("PSNR"), std::string::npos);
  CmdResult d = Sh(Dec() + " " + P("s.csrbf") + " -o " + P("s.ply"));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  auto cloud = ReadPlyFile(P("s.ply"));
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->normal_source, NormalSource::kFromFile);
  EXPECT_GT(cloud->positions.size(), 700u);
  EXPECT_LE(cloud->positions.size(), 800u);
  for (const Vec3& p : cloud->positions) EXPECT_NEAR(Norm(p), 1.0, 0.01);
}

TEST_F(Cli, PipesThroughStdinAndStdout) {
  CmdResult r = Sh(Enc() + " builtin:sphere -o - --points 300 -q | " + Dec() + " - -o - > " + P("p.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto cloud = ReadPlyFile(P("p.ply"));
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_GT(cloud->positions.size(), 250u);
}

TEST_F(Cli, RefusesToOverwriteWithoutForce) {
  { std::ofstream(P("keep.csrbf")) << "precious"; }
  CmdResult r = Sh(Enc() + " builtin:sphere -o " + P("keep.csrbf") + " --points 100");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("-f"), std::string::npos) << r.err;
  std::ifstream in(P("keep.csrbf"));
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "precious");
  EXPECT_EQ(Sh(Enc() + " builtin:sphere -o " + P("keep.csrbf") + " --points 100 -f -q").exit_code, 0);
}

TEST_F(Cli, CorruptInputGivesAnErrorAndNoOutput) {
  ASSERT_EQ(Sh(Enc() + " builtin:sphere -q -o " + P("c.csrbf") + " --points 200").exit_code, 0);
  std::fstream f(P("c.csrbf"), std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(150);
  f.put('\x5a');
  f.close();
  CmdResult r = Sh(Dec() + " " + P("c.csrbf") + " -o " + P("c.ply"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("at byte"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(P("c.ply")));
  EXPECT_EQ(Sh(Info() + " " + P("c.csrbf")).exit_code, 1);
}

TEST_F(Cli, JsonParses) {
  CmdResult e = Sh(Enc() + " builtin:sphere -o " + P("j.csrbf") + " --points 300 --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  std::ofstream(P("e.json")) << e.out;
  CmdResult i = Sh(Info() + " " + P("j.csrbf") + " --json --psnr builtin:sphere");
  ASSERT_EQ(i.exit_code, 0) << i.err;
  std::ofstream(P("i.json")) << i.out;
  const std::string check =
      "python3 -c \"import json,sys; d=json.load(open(sys.argv[1])); "
      "[d[k] for k in sys.argv[2].split(',')]; d['streams']['positions']['bytes']\" ";
  EXPECT_EQ(Sh(check + P("e.json") + " format_version,kernel,points,centers,sigma,delta,"
                                     "position_bits,normal_bits,coefficient_mode,file_bytes,"
                                     "psnr_db,input_points,kept_points,seconds")
                .exit_code,
            0)
      << e.out;
  EXPECT_EQ(Sh(check + P("i.json") + " format_version,kernel,points,centers,sigma,delta,"
                                     "position_bits,normal_bits,coefficient_mode,file_bytes,"
                                     "psnr_db,d1_psnr_db,d2_psnr_db")
                .exit_code,
            0)
      << i.out;
}

TEST_F(Cli, CentersFileAloneDefinesTheFunction) {
  ASSERT_EQ(Sh(Enc() + " builtin:torus -q -o " + P("t.csrbf") + " --points 400").exit_code, 0);
  ASSERT_EQ(Sh(Dec() + " " + P("t.csrbf") + " --centers " + P("c.ply")).exit_code, 0);
  auto centers = ReadPlyFile(P("c.ply"), PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(centers.ok()) << centers.status().ToString();
  double sigma = 0;
  std::string kernel;
  for (const std::string& c : centers->comments) {
    if (c.rfind("sigma ", 0) == 0) sigma = std::stod(c.substr(6));
    if (c.rfind("kernel ", 0) == 0) kernel = c.substr(7);
  }
  ASSERT_EQ(kernel, "c2");
  ASSERT_GT(sigma, 0);
  const PlyProperty* lambda = nullptr;
  for (const PlyProperty& p : centers->extra)
    if (p.name == "lambda") lambda = &p;
  ASSERT_NE(lambda, nullptr);
  // f from the PLY alone, by the spec's reference sum, against the library.
  std::ifstream in(P("t.csrbf"), std::ios::binary);
  Bytes bytes((std::istreambuf_iterator<char>(in)), {});
  auto dec = DecodeFile(bytes);
  ASSERT_TRUE(dec.ok());
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(centers->positions.size(), dec->centers.size());
  for (const Vec3& x : {Vec3{1.0, 0.0, 0.3}, Vec3{0.0, 1.3, 0.0}, Vec3{-1.2, 0.1, -0.1}}) {
    double sum = 0;
    for (size_t j = 0; j < centers->positions.size(); ++j) {
      double r = Norm(x - centers->positions[j]) / sigma;
      if (r < 1) sum += lambda->values[j] * std::pow(1 - r, 4) * (4 * r + 1);
    }
    EXPECT_NEAR(sum, f->Value(x), 1e-9 * (1 + std::abs(sum)));
  }
}

TEST_F(Cli, TargetPsnrIsReached) {
  CmdResult r = Sh(Enc() + " builtin:sphere -o " + P("t.csrbf") + " --target-psnr 60 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  size_t at = r.out.find("\"psnr_db\":");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(std::stod(r.out.substr(at + 10)), 60.0) << r.out;
}

}  // namespace
}  // namespace csrbf
