// csrbf-enc's input screening and progress as a user sees them: warnings on
// stderr for outliers and inverted normals, the options that keep the
// input as given, the fields in --json, and -v's one line per stage when
// stderr is a file.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

// An ASCII PLY of a Fibonacci sphere (radius 1), normals outward or inward,
// with `extra` points at (far, far / 2, 0).
void WriteSphere(const std::string& path, int n, bool inward, int extra = 0, double far = 0) {
  std::ofstream f(path);
  f << "ply\nformat ascii 1.0\nelement vertex " << n + extra
    << "\nproperty double x\nproperty double y\nproperty double z\n"
       "property double nx\nproperty double ny\nproperty double nz\nend_header\n";
  f.precision(17);
  const double s = inward ? -1 : 1;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n;
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    const double g = i * 0.6180339887498949;
    const double phi = 2 * 3.14159265358979323846 * (g - std::floor(g));
    const double x = rho * std::cos(phi), y = rho * std::sin(phi);
    f << x << ' ' << y << ' ' << z << ' ' << s * x << ' ' << s * y << ' ' << s * z << '\n';
  }
  for (int j = 0; j < extra; ++j) f << far + j << ' ' << far / 2 << " 0 0 0 1\n";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST_F(Cli, OutliersAreRemovedWithAWarningUnlessKept) {
  WriteSphere(P("clean.ply"), 2000, false);
  WriteSphere(P("dirty.ply"), 2000, false, 1, 1e30);
  auto clean = Sh(Enc() + " " + P("clean.ply") + " -o " + P("c.csrbf"));
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(clean.err.find("warning"), std::string::npos) << clean.err;
  auto dirty = Sh(Enc() + " " + P("dirty.ply") + " -o " + P("d.csrbf") + " --json");
  ASSERT_EQ(dirty.exit_code, 0) << dirty.err;
  EXPECT_NE(dirty.err.find("warning: removed 1 gross outlier"), std::string::npos) << dirty.err;
  EXPECT_NE(dirty.out.find("\"outliers\":1"), std::string::npos) << dirty.out;
  EXPECT_NE(dirty.out.find("\"outliers_removed\":true"), std::string::npos);
  EXPECT_EQ(Slurp(P("c.csrbf")), Slurp(P("d.csrbf")));
  // -q: no warning either.
  auto quiet = Sh(Enc() + " " + P("dirty.ply") + " -o " + P("q.csrbf") + " -q");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");
  // Kept (100 radii out, so that the grid still holds the sphere): a
  // warning that says what it costs.
  WriteSphere(P("near.ply"), 2000, false, 1, 100);
  auto kept = Sh(Enc() + " " + P("near.ply") + " -o " + P("k.csrbf") + " --keep-outliers");
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_NE(kept.err.find("warning: kept 1 gross outlier"), std::string::npos) << kept.err;
}

TEST_F(Cli, InvertedNormalsAreFlippedWithAWarningUnlessKept) {
  WriteSphere(P("out.ply"), 2000, false);
  WriteSphere(P("in.ply"), 2000, true);
  ASSERT_EQ(Sh(Enc() + " " + P("out.ply") + " -o " + P("o.csrbf") + " -q").exit_code, 0);
  auto in = Sh(Enc() + " " + P("in.ply") + " -o " + P("i.csrbf"));
  ASSERT_EQ(in.exit_code, 0) << in.err;
  EXPECT_NE(in.err.find("warning: the normals point inward"), std::string::npos) << in.err;
  EXPECT_NE(in.err.find("flipped"), std::string::npos) << in.err;
  EXPECT_EQ(Slurp(P("o.csrbf")), Slurp(P("i.csrbf")));
  auto kept = Sh(Enc() + " " + P("in.ply") + " -o " + P("k.csrbf") + " --keep-normals --json");
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_NE(kept.err.find("inside out"), std::string::npos) << kept.err;
  EXPECT_NE(kept.out.find("\"normals_inverted\":true"), std::string::npos) << kept.out;
  EXPECT_NE(kept.out.find("\"normals_flipped\":false"), std::string::npos) << kept.out;
  EXPECT_NE(Slurp(P("o.csrbf")), Slurp(P("k.csrbf")));
}

TEST_F(Cli, VerbosePrintsOneLinePerStageInOrderToAFile) {
  // stderr is a file here (Sh redirects it): the bar is not drawn, -v lines are.
  auto r = Sh(Enc() + " builtin:torus -o " + P("t.csrbf") + " --points 2000 -v");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "a progress bar went to a file";
  const std::vector<std::string> order = {"screening", "curvature",    "subsampling", "geometry",
                                          "fit",       "coefficients", "quality",     "done"};
  size_t at = 0;
  for (const std::string& stage : order) {
    const std::string line = "s] " + stage + "\n";
    const size_t found = r.err.find(line, at);
    ASSERT_NE(found, std::string::npos) << stage << " missing or out of order in\n" << r.err;
    EXPECT_EQ(r.err.find(line, found + 1), std::string::npos) << stage << " twice";
    at = found;
  }
  // Without -v and not on a terminal: no progress at all.
  auto plain = Sh(Enc() + " builtin:torus -o " + P("u.csrbf") + " --points 2000");
  ASSERT_EQ(plain.exit_code, 0);
  EXPECT_EQ(plain.err, "");
}

}  // namespace
}  // namespace csrbf
