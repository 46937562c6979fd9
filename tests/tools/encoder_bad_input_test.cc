// csrbf-enc on the inputs a scanner or a careless script produces (issue
// "robustness", "The encoder on bad input"): each must give either a sensible
// result (exit 0, a file that decodes) or a clear error (exit 1, one line on
// stderr naming the problem), never a crash, and never a partial output file:
// on failure the output path does not exist and no temporary file is left
// beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

struct PlyPoint {
  double x, y, z, nx, ny, nz;
};

// An ASCII PLY whose header claims `claimed` vertices (default: as many as given).
std::string AsciiPly(const std::vector<PlyPoint>& pts, long claimed = -1) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " +
                  std::to_string(claimed < 0 ? long(pts.size()) : claimed) +
                  "\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
  char line[256];
  for (const PlyPoint& p : pts) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %.9g %.9g\n", p.x, p.y, p.z, p.nx, p.ny,
                  p.nz);
    s += line;
  }
  return s;
}

// A binary little-endian PLY (float32) of the points, cut after `keep_bytes`
// bytes of vertex data (default: all of it).
std::string BinaryPly(const std::vector<PlyPoint>& pts, long keep_bytes = -1) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(pts.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
  std::string body;
  for (const PlyPoint& p : pts)
    for (double v : {p.x, p.y, p.z, p.nx, p.ny, p.nz}) {
      const float f = float(v);
      char b[4];
      std::memcpy(b, &f, 4);  // the test machines are little-endian (x86-64, arm64)
      body.append(b, 4);
    }
  if (keep_bytes >= 0) body.resize(size_t(keep_bytes));
  return s + body;
}

// A 30 x 30 patch of a sphere of radius 1: a small, well-behaved scan.
std::vector<PlyPoint> SpherePatch(double scale = 1.0) {
  std::vector<PlyPoint> pts;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      const double th = 0.3 + 0.05 * i, ph = 0.05 * j;
      const double nx = std::sin(th) * std::cos(ph), ny = std::sin(th) * std::sin(ph),
                   nz = std::cos(th);
      pts.push_back({scale * nx, scale * ny, scale * nz, nx, ny, nz});
    }
  return pts;
}

class EncoderBadInput : public Cli {
 protected:
  enum class Expect { kResultOrError, kError };

  // Writes `contents` to in.ply, runs csrbf-enc on it and checks the outcome.
  void Check(const std::string& what, const std::string& contents, Expect expect,
             const std::string& extra_args = "") {
    SCOPED_TRACE(what);
    const std::string in = P("in.ply"), out = P("out.csrbf");
    std::filesystem::remove(out);
    {
      std::ofstream f(in, std::ios::binary);
      f << contents;
    }
    CmdResult r = Sh(Enc() + " " + in + " -o " + out + " -q " + extra_args);
    // Exactly the input may remain in the directory on failure; on success the
    // output joins it. Nothing else (no temporary, no partial file).
    size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      (void)e;
      ++entries;
    }
    if (r.exit_code == 0) {
      ASSERT_NE(expect, Expect::kError) << "accepted: " << r.err;
      ASSERT_TRUE(std::filesystem::exists(out));
      EXPECT_EQ(entries, 2u);
      std::ifstream f(out, std::ios::binary);
      Bytes bytes((std::istreambuf_iterator<char>(f)), {});
      auto d = DecodeFile(bytes);
      ASSERT_TRUE(d.ok()) << d.status().ToString();
      auto fn = d->MakeImplicit();
      ASSERT_TRUE(fn.ok()) << fn.status().ToString();
      EXPECT_TRUE(std::isfinite(fn->Value(d->positions[0])));
      ++accepted_;
      return;
    }
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_GT(r.err.size(), 20u) << "the message should name the problem: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(entries, 1u) << "something besides the input was left behind";
    ++refused_;
  }
  int accepted_ = 0, refused_ = 0;
};

TEST_F(EncoderBadInput, MalformedFilesAreRefusedWithNoOutput) {
  const std::vector<PlyPoint> good = SpherePatch();
  Check("empty file", "", Expect::kError);
  Check("not a PLY", "hello world\n", Expect::kError);
  Check("header only, no end_header", "ply\nformat ascii 1.0\nelement vertex 3\n", Expect::kError);
  Check("header claiming zero vertices", AsciiPly({}, 0), Expect::kError);
  Check("claims more vertices than it holds (ascii)", AsciiPly(good, long(good.size()) + 10),
        Expect::kError);
  Check("claims 2^31 vertices", AsciiPly(good, 2147483648L), Expect::kError);
  Check("truncated binary PLY (mid-vertex)", BinaryPly(good, long(good.size()) * 24 - 7),
        Expect::kError);
  Check("truncated binary PLY (half the vertices)", BinaryPly(good, long(good.size()) * 12),
        Expect::kError);
  std::vector<PlyPoint> nan_pos = good, inf_pos = good, nan_n = good, zero_n = good;
  nan_pos[17].y = NAN;
  inf_pos[3].z = INFINITY;
  nan_n[40].nx = NAN;
  zero_n[5].nx = zero_n[5].ny = zero_n[5].nz = 0;
  Check("NaN in a position", AsciiPly(nan_pos), Expect::kError);
  Check("Inf in a position", AsciiPly(inf_pos), Expect::kError);
  Check("NaN in a normal", AsciiPly(nan_n), Expect::kError);
  // A zero-length normal may be refused, or repaired (re-estimated); either
  // is acceptable if said clearly.
  Check("a zero-length normal", AsciiPly(zero_n), Expect::kResultOrError);
  EXPECT_GE(refused_, 11);
}

TEST_F(EncoderBadInput, DegenerateButValidScansGiveAResultOrAClearError) {
  const std::vector<PlyPoint> good = SpherePatch();
  Check("well-formed control", AsciiPly(good), Expect::kResultOrError, "--points 300");
  EXPECT_EQ(accepted_, 1) << "the control must encode";
  Check("one point", AsciiPly({{1, 2, 3, 0, 0, 1}}), Expect::kResultOrError);
  Check("two points", AsciiPly({{0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 1}}), Expect::kResultOrError);
  Check("all points equal", AsciiPly(std::vector<PlyPoint>(200, {5, 5, 5, 0, 1, 0})),
        Expect::kResultOrError);
  std::vector<PlyPoint> dup;
  for (int k = 0; k < 20; ++k) dup.insert(dup.end(), good.begin(), good.begin() + 100);
  Check("every point twenty times", AsciiPly(dup), Expect::kResultOrError, "--points 50");
  std::vector<PlyPoint> plane, line;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) plane.push_back({i * 0.1, j * 0.1, 0, 0, 0, 1});
  for (int i = 0; i < 300; ++i) line.push_back({i * 0.01, 0, 0, 0, 1, 0});
  Check("all points on a plane", AsciiPly(plane), Expect::kResultOrError, "--points 300");
  Check("all points on a line", AsciiPly(line), Expect::kResultOrError, "--points 100");
  Check("1e30 scale", AsciiPly(SpherePatch(1e30)), Expect::kResultOrError, "--points 300");
  Check("1e-30 scale", AsciiPly(SpherePatch(1e-30)), Expect::kResultOrError, "--points 300");
  Check("binary, intact", BinaryPly(good), Expect::kResultOrError, "--points 300");
}

}  // namespace
}  // namespace csrbf
