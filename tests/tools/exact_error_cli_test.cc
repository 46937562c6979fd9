// The exact error in the tools: csrbf-enc --json and csrbf-info --psnr
// (text and --json) print it beside the paper's figure, under the keys the
// README lists, and the two tools agree on the same file and input.
#include <cmath>
#include <string>

#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

// The number after "key": in a flat JSON object (NaN when absent).
double JsonNumber(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

const char* const kKeys[] = {
    "exact_forward_psnr_db", "exact_forward_rms_psnr_db", "exact_forward_rms",
    "exact_forward_mean", "exact_forward_p99", "exact_forward_max", "exact_forward_points",
    "exact_unreachable_points", "exact_reverse_psnr_db", "exact_reverse_rms_psnr_db",
    "exact_reverse_rms", "exact_reverse_mean", "exact_reverse_p99", "exact_reverse_max",
    "exact_reverse_samples", "exact_symmetric_psnr_db", "exact_symmetric_rms", "hausdorff",
    "exact_mesh_resolution", "exact_mesh_min_support_weight", "exact_mesh_coverage_radius"};

TEST_F(Cli, ExactErrorInBothToolsAgrees) {
  CmdResult e = Sh(Enc() + " builtin:torus -o " + P("t.csrbf") + " --points 1500 --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  CmdResult i = Sh(Info() + " " + P("t.csrbf") + " --json --psnr builtin:torus");
  ASSERT_EQ(i.exit_code, 0) << i.err;
  for (const char* key : kKeys) {
    SCOPED_TRACE(key);
    const double a = JsonNumber(e.out, key), b = JsonNumber(i.out, key);
    EXPECT_TRUE(std::isfinite(a)) << e.out;
    EXPECT_EQ(a, b);  // one file, one input, one metric
  }
  EXPECT_EQ(JsonNumber(e.out, "exact_mesh_resolution"), 256);
  EXPECT_EQ(JsonNumber(e.out, "exact_mesh_min_support_weight"), 1);
  EXPECT_EQ(JsonNumber(e.out, "exact_unreachable_points"), 0);
  EXPECT_EQ(JsonNumber(e.out, "exact_reverse_samples"), 100000);
  // The mean-based figure is the paper's definition, so it sits beside the
  // paper's Taubin figure; the RMS-based one is never above it.
  EXPECT_GE(JsonNumber(e.out, "exact_forward_psnr_db"), JsonNumber(e.out, "exact_forward_rms_psnr_db"));
  EXPECT_NE(i.out.find("\"exact_reverse_reference\":\"points-with-normals\""), std::string::npos)
      << i.out;

  CmdResult text = Sh(Info() + " " + P("t.csrbf") + " --psnr builtin:torus");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("PSNR (paper, Taubin distance)"), std::string::npos);
  EXPECT_NE(text.out.find("exact distances (mesh of the zero set at resolution 256, support "
                          "weight >= 1"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("symmetric PSNR"), std::string::npos);
}

TEST_F(Cli, PlainEncodeSkipsTheExactError) {
  // Without --json or -v the summary has no exact figures and pays nothing.
  CmdResult e = Sh(Enc() + " builtin:sphere -o " + P("s.csrbf") + " --points 300");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(e.out.find("exact"), std::string::npos) << e.out;
  CmdResult v = Sh(Enc() + " builtin:sphere -f -o " + P("s.csrbf") + " --points 300 -v");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("exact forward PSNR"), std::string::npos) << v.out;
}

TEST_F(Cli, InfoMeasuresTheMeshOfTheSupportWeightFloorItIsGiven) {
  // The cow at a quarter of its points grows sheets where the support fades
  // (BENCHMARKS.md, "Mesh extraction at the edge of the support"): without
  // the floor the reverse error counts them, with it (the default) not; the
  // forward figure is measured on f and does not move.
  const std::string cow = std::string(CSRBF_SHARED_DATA_DIR) + "/cow.ply";
  CmdResult e = Sh(Enc() + " " + cow + " -o " + P("c.csrbf") + " --ratio 0.25");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  CmdResult floor = Sh(Info() + " " + P("c.csrbf") + " --json --psnr " + cow);
  CmdResult none =
      Sh(Info() + " " + P("c.csrbf") + " --json --psnr " + cow + " --min-support-weight 0");
  ASSERT_EQ(floor.exit_code, 0) << floor.err;
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_EQ(JsonNumber(floor.out, "exact_mesh_min_support_weight"), 1);
  EXPECT_EQ(JsonNumber(none.out, "exact_mesh_min_support_weight"), 0);
  EXPECT_GT(JsonNumber(floor.out, "exact_reverse_rms_psnr_db"),
            JsonNumber(none.out, "exact_reverse_rms_psnr_db") + 3);
  EXPECT_NEAR(JsonNumber(floor.out, "exact_forward_rms_psnr_db"),
              JsonNumber(none.out, "exact_forward_rms_psnr_db"), 0.05);
  CmdResult bad = Sh(Info() + " " + P("c.csrbf") + " --psnr " + cow + " --min-support-weight -2");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  // The coverage gate at one spacing trims part of the sheets the floor
  // leaves (BENCHMARKS.md, "Coverage gate": 43.3 to 49.5 dB); f, and so the
  // forward figure, is the same.
  CmdResult gated =
      Sh(Info() + " " + P("c.csrbf") + " --json --psnr " + cow + " --coverage-radius 1");
  ASSERT_EQ(gated.exit_code, 0) << gated.err;
  EXPECT_EQ(JsonNumber(floor.out, "exact_mesh_coverage_radius"), 0);
  EXPECT_EQ(JsonNumber(gated.out, "exact_mesh_coverage_radius"), 1);
  EXPECT_GT(JsonNumber(gated.out, "exact_reverse_rms_psnr_db"),
            JsonNumber(floor.out, "exact_reverse_rms_psnr_db") + 3);
  EXPECT_NEAR(JsonNumber(gated.out, "exact_forward_rms_psnr_db"),
              JsonNumber(floor.out, "exact_forward_rms_psnr_db"), 0.05);
}

}  // namespace
}  // namespace csrbf
