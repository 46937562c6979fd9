// Options that used to be resolved silently (issue 14, item 12): conflicting
// point counts, a repeated single-valued option, --render under a non-PNG
// name. Each is a usage error: exit 2, one line naming both sides, and
// nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

void ExpectUsage(const CmdResult& r, const std::string& cmd, const std::vector<std::string>& named) {
  EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << cmd << "\n" << r.err;
  for (const std::string& n : named) EXPECT_NE(r.err.find(n), std::string::npos) << cmd << "\n" << r.err;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

using CliOptions = Cli;

TEST_F(CliOptions, AnyTwoWaysOfChoosingThePointCountConflict) {
  const std::vector<std::string> counts = {"--points 100", "--ratio 0.5", "--min-density",
                                           "--target-psnr 60", "--target-size 4000"};
  for (size_t i = 0; i < counts.size(); ++i)
    for (size_t j = 0; j < counts.size(); ++j) {
      if (i == j) continue;
      const std::string cmd =
          Enc() + " builtin:sphere -o " + P("o.csrbf") + " " + counts[i] + " " + counts[j];
      const std::string a = counts[i].substr(0, counts[i].find(' '));
      const std::string b = counts[j].substr(0, counts[j].find(' '));
      ExpectUsage(Sh(cmd), cmd, {a + " and " + b});
    }
  EXPECT_FALSE(fs::exists(P("o.csrbf")));
}

TEST_F(CliOptions, ARepeatedOptionIsAUsageErrorNamingBothValues) {
  for (const auto& [cmd, named] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {Enc() + " builtin:sphere -o " + P("a.csrbf") + " -o " + P("b.csrbf"),
            {"-o '" + P("a.csrbf") + "' and -o '" + P("b.csrbf") + "'"}},
           {Enc() + " builtin:sphere -o " + P("a.csrbf") + " --output=" + P("b.csrbf"),
            {"-o '" + P("a.csrbf") + "' and --output '" + P("b.csrbf") + "'"}},
           {Enc() + " builtin:sphere -o " + P("a.csrbf") + " --points 100 --points 200",
            {"--points '100' and --points '200'"}},
           {Enc() + " builtin:sphere -o " + P("a.csrbf") + " --coef lossless --coef lossy:12",
            {"'lossless'", "'lossy:12'"}},
           {Dec() + " x.csrbf -o " + P("a.ply") + " --output " + P("b.ply"), {"a.ply", "b.ply"}},
           {Dec() + " x.csrbf --mesh " + P("a.obj") + " --resolution 64 --resolution=32",
            {"'64'", "'32'"}},
           {Info() + " x.csrbf --psnr a.ply --psnr b.ply", {"a.ply", "b.ply"}},
       })
    ExpectUsage(Sh(cmd), cmd, named);
  EXPECT_FALSE(fs::exists(P("a.csrbf")));
  EXPECT_FALSE(fs::exists(P("b.csrbf")));
  // Flags may repeat harmlessly.
  CmdResult flags = Sh(Enc() + " builtin:sphere -q -q --json --json -o " + P("f.csrbf") +
                       " --points 100");
  EXPECT_EQ(flags.exit_code, 0) << flags.err;
}

// --coef predicted with --prediction-iterations writes coefficient mode 4
// (spec §10.13); the iteration count applies to the modes that predict only.
TEST_F(CliOptions, PredictedCoefficientsAndTheirIterationCount) {
  CmdResult ok = Sh(Enc() + " builtin:sphere -o " + P("p.csrbf") +
                    " --points 300 --coef predicted --prediction-iterations 12 --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("\"coefficient_mode\":\"predicted\""), std::string::npos) << ok.out;
  CmdResult info = Sh(Info() + " " + P("p.csrbf"));
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("predicted"), std::string::npos) << info.out;
  for (const char* coef : {"lossless-zstd", "lossy:12", "lossy-adaptive:14"}) {
    const std::string cmd = Enc() + " builtin:sphere -o " + P("q.csrbf") + " --coef " + coef +
                            " --prediction-iterations 8";
    ExpectUsage(Sh(cmd), cmd, {"--prediction-iterations"});
  }
  const std::string zero =
      Enc() + " builtin:sphere -o " + P("q.csrbf") + " --coef predicted --prediction-iterations 0";
  EXPECT_EQ(Sh(zero).exit_code, 2);
  EXPECT_FALSE(fs::exists(P("q.csrbf")));
}

TEST_F(CliOptions, LeastSquaresFitIsReportedAndNeedsStoredCoefficients) {
  CmdResult ls = Sh(Enc() + " builtin:sphere -o " + P("ls.csrbf") +
                    " --points 300 --fit least-squares --json");
  ASSERT_EQ(ls.exit_code, 0) << ls.err;
  EXPECT_NE(ls.out.find("\"fit\":\"least-squares\""), std::string::npos) << ls.out;
  EXPECT_NE(ls.out.find("\"least_squares_iterations\""), std::string::npos) << ls.out;
  CmdResult interpolated = Sh(Enc() + " builtin:sphere -o " + P("in.csrbf") +
                              " --points 300 --fit interpolate --json");
  ASSERT_EQ(interpolated.exit_code, 0) << interpolated.err;
  EXPECT_NE(interpolated.out.find("\"fit\":\"interpolate\""), std::string::npos)
      << interpolated.out;
  // auto, the default: least squares, but interpolation with the predicted
  // mode or when every point is kept.
  CmdResult automatic = Sh(Enc() + " builtin:sphere -o " + P("auto.csrbf") + " --points 300 --json");
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  EXPECT_NE(automatic.out.find("\"fit\":\"least-squares\""), std::string::npos) << automatic.out;
  CmdResult all_kept = Sh(Enc() + " builtin:sphere -o " + P("all.csrbf") + " --ratio 1 --fit auto --json");
  ASSERT_EQ(all_kept.exit_code, 0) << all_kept.err;
  EXPECT_NE(all_kept.out.find("\"fit\":\"interpolate\""), std::string::npos) << all_kept.out;
  CmdResult auto_predicted = Sh(Enc() + " builtin:sphere -o " + P("auto_q.csrbf") +
                                " --points 300 --coef predicted --json");
  ASSERT_EQ(auto_predicted.exit_code, 0) << auto_predicted.err;
  EXPECT_NE(auto_predicted.out.find("\"fit\":\"interpolate\""), std::string::npos)
      << auto_predicted.out;
  const std::string predicted = Enc() + " builtin:sphere -o " + P("q.csrbf") +
                                " --fit least-squares --coef predicted";
  ExpectUsage(Sh(predicted), predicted, {"--fit least-squares", "predicted"});
  const std::string unknown = Enc() + " builtin:sphere -o " + P("q.csrbf") + " --fit cubic";
  ExpectUsage(Sh(unknown), unknown, {"--fit", "cubic"});
  EXPECT_FALSE(fs::exists(P("q.csrbf")));
}

TEST_F(CliOptions, LeastSquaresWeightReachesTheFitAndNeedsALeastSquaresFit) {
  const std::string ls = Enc() + " builtin:sphere --points 300 --fit least-squares -q -o ";
  ASSERT_EQ(Sh(ls + P("w4.csrbf")).exit_code, 0);
  ASSERT_EQ(Sh(ls + P("w1.csrbf") + " --least-squares-weight 1").exit_code, 0);
  ASSERT_EQ(Sh(ls + P("w4b.csrbf") + " --least-squares-weight 4").exit_code, 0);
  EXPECT_EQ(ReadAll(P("w4.csrbf")), ReadAll(P("w4b.csrbf")));  // 4 is the default
  EXPECT_NE(ReadAll(P("w4.csrbf")), ReadAll(P("w1.csrbf")));
  const std::string interpolate = Enc() + " builtin:sphere -o " + P("wi.csrbf") +
                                  " --points 300 --fit interpolate --least-squares-weight 2";
  ExpectUsage(Sh(interpolate), interpolate, {"--least-squares-weight", "--fit least-squares"});
  for (const char* v : {"0", "-1", "abc", "nan"}) {
    const std::string cmd = ls + P("wv.csrbf") + " --least-squares-weight " + v;
    ExpectUsage(Sh(cmd), cmd, {"--least-squares-weight", v});
  }
  EXPECT_FALSE(fs::exists(P("wi.csrbf")));
  EXPECT_FALSE(fs::exists(P("wv.csrbf")));
}

TEST_F(CliOptions, MinSupportWeightMustBeANonNegativeNumber) {
  for (const char* v : {"-1", "abc", "nan", "1e7"}) {
    const std::string cmd = Dec() + " x.csrbf --mesh " + P("m.obj") + " --min-support-weight " + v;
    ExpectUsage(Sh(cmd), cmd, {"--min-support-weight", v});
  }
}

TEST_F(CliOptions, CoverageRadiusMustBeANonNegativeNumber) {
  for (const char* v : {"-1", "abc", "nan", "1e7"}) {
    const std::string cmd = Dec() + " x.csrbf --mesh " + P("m.obj") + " --coverage-radius " + v;
    ExpectUsage(Sh(cmd), cmd, {"--coverage-radius", v});
  }
}

TEST_F(CliOptions, RenderRefusesNamesOfOtherImageFormats) {
  for (const char* name : {"r.jpg", "r.JPEG", "r.png.gif", "dir.png/r.webp"}) {
    const std::string cmd = Dec() + " x.csrbf --render " + P(name);
    const std::string base = fs::path(name).filename().string();
    ExpectUsage(Sh(cmd), cmd, {"PNG", base});
  }
  // .png in any case, and names without an extension, are accepted (the
  // error is then about the missing input).
  for (const char* name : {"r.png", "r.PNG", "render"}) {
    CmdResult r = Sh(Dec() + " " + P("missing.csrbf") + " --render " + P(name));
    EXPECT_EQ(r.exit_code, 1) << name << "\n" << r.err;
    EXPECT_NE(r.err.find("missing.csrbf"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace csrbf
