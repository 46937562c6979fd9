// The sections of csrbf-bench, one per figure or table of the issue
// "benchmarks" (see BENCHMARKS.md). Each appends its text, tables and plots
// to the Report; a failing baseline (missing binary, failed fit) becomes a
// line in the report, not an error: only I/O failures of the report itself
// are returned as errors.
#ifndef CSRBF_TOOLS_BENCH_SECTIONS_H_
#define CSRBF_TOOLS_BENCH_SECTIONS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "csrbf/status.h"
#include "tools/bench/bench_model.h"
#include "tools/bench/report.h"

namespace csrbf::bench {

struct BenchConfig {
  bool quick = false;
  int repeats = 3;                     // timings are medians over this many runs
  std::string self_exe;                // this binary, for the scaling children
  std::string work_dir;                // scratch files (PLY, .drc, raw coefficients)
  std::vector<uint64_t> scaling_sizes; // generated input sizes for the scaling section
};

// Point counts the PSNR curves are drawn at, for model m.
std::vector<uint32_t> CurveCounts(const Model& m, const BenchConfig& c);
// The alpha = 1 ladder down to the smallest of `counts`, for the curve
// sections; nullopt, with the reason written into the open section, when
// the model is too small for the figure or the subsampling fails.
std::optional<Ladder> CurveLadder(const Model& m, const std::vector<uint32_t>& counts,
                                  Report* r);

Status RunKernels(const Model& m, const BenchConfig& c, Report* r);        // paper Figure 1
Status RunCostHistogram(const Model& m, const BenchConfig& c, Report* r);  // paper Figure 3
// Paper Figure 4; `mesh_path` is the PLY the VTK decimations read (empty: none).
Status RunSubsamplers(const Model& m, const std::string& mesh_path, const BenchConfig& c,
                      Report* r);
Status RunRateDistortion(const Model& m, const BenchConfig& c, Report* r);  // paper Figure 6
Status RunTimings(const Model& m, const BenchConfig& c, Report* r);
Status RunCoefficientCoders(const Model& m, const BenchConfig& c, Report* r);
Status RunRenders(const Model& m, const std::string& mesh_path, const BenchConfig& c, Report* r);
Status RunScaling(const BenchConfig& c, Report* r);
// Not per model: every model spec in one table (encoder_defaults.cc).
Status RunEncoderDefaults(const std::vector<std::string>& specs, const BenchConfig& c,
                          Report* r);

// The hidden child mode of the scaling section: encodes a generated noisy
// torus of n points to `count` ("1%", "10%", a point count, or "default")
// and prints one line of figures on stdout. Returns the exit code.
int RunScalingChild(uint64_t n, const std::string& count);
// The hidden child mode of the defaults section: encodes the model `spec`
// (a PLY path, builtin:NAME or generated:torus-N) with the default options,
// as given, with inverted normals or with outliers added (`variant`:
// as-given, inverted, outliers), and prints one line of figures.
int RunDefaultsChild(const std::string& spec, const std::string& variant);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_SECTIONS_H_
