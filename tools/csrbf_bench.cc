// csrbf-bench: reproduces the paper's figures against the baselines and
// writes CSV, SVG plots, PNG renders and BENCHMARKS.md into a directory.
//
//   csrbf-bench [MODEL ...] -o DIR [--only LIST] [--repeats N] [--scaling-sizes LIST]
//               [--data DIR] [--models LIST] [--sizes LIST]
//   csrbf-bench --quick -o DIR
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tools/bench/machine.h"
#include "tools/bench/report.h"
#include "tools/bench/sections.h"
#include "tools/common/args.h"
#include "tools/common/version.h"

namespace {

using namespace csrbf;
using namespace csrbf::bench;

constexpr char kTool[] = "csrbf-bench";
const char* const kSections[] = {"kernels",  "cost",         "subsamplers", "rate",
                                 "timings",  "coefficients", "renders",     "scaling",
                                 "defaults", "predicted",    "corpus",      "rd"};

void Help() {
  std::printf(
      "Usage: csrbf-bench [MODEL ...] -o DIR [options]\n"
      "Reproduces the figures of Kitago & Gopi 2006 against the baselines and writes\n"
      "DIR/*.csv, DIR/*.svg, DIR/*.png, one DIR/<section>.md per section and\n"
      "DIR/BENCHMARKS.md. MODEL is a PLY file or builtin:torus / builtin:sphere\n"
      "(default builtin:torus). External baselines (draco_encoder, zstd, xz, 7z)\n"
      "are optional: a missing one is named in the report.\n\n"
      "  -o DIR              output directory (created)\n"
      "  --quick             a reduced run on a small generated model (< 1 minute)\n"
      "  --only LIST         comma-separated sections: kernels, cost, subsamplers,\n"
      "                      rate, timings, coefficients, renders, scaling,\n"
      "                      defaults (the encoder's defaults and input screening\n"
      "                      over every MODEL in one table) and predicted (stored\n"
      "                      against decoder-computed coefficients) run on the\n"
      "                      MODEL arguments; corpus and rd on the corpus: every\n"
      "                      PLY in --data plus the generated shapes adaptive,\n"
      "                      thin, cad, noisy, open, far\n"
      "  --data DIR          the corpus's PLY folder (default $CSRBF_SHARED_DATA_DIR,\n"
      "                      else ../shared/data)\n"
      "  --models LIST       comma-separated corpus model names (default: all)\n"
      "  --sizes LIST        corpus sizes: point counts, or fractions (< 1) of each\n"
      "                      model (default 2000,5000,10000; 0.1,0.25,0.5 for a model\n"
      "                      under 20,000 points); the rd curve adds 1,000 points\n"
      "                      (5%%) only with the default\n"
      "  --cache DIR         save each corpus model's results in DIR and reuse them\n"
      "                      when present (resume a run; share one DIR between\n"
      "                      processes run on --models subsets, then run once more\n"
      "                      over all models to write the sections)\n"
      "  --random-seeds N    uniform random subsets per corpus size, seeds 1..N; the\n"
      "                      summary compares ours with their median (default 5,\n"
      "                      quick 2)\n"
      "  --metric-threads N  threads of the exact metric (default 2)\n"
      "  --repeats N         runs per timing (median reported; default 3, quick 2)\n"
      "  --scaling-sizes L   comma-separated input sizes for the scaling section\n"
      "                      (default 10000,100000,1000000,10000000; quick 2000,10000)\n"
      "  -h, --help          this text\n");
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string SelfExe(const char* argv0) {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

std::string ShellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789-_./=:,") == std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

int main(int argc, char** argv) {
  tools::Args args(argc, argv, kTool);
  std::vector<std::string> models;
  std::string out_dir;
  std::set<std::string> only;
  BenchConfig cfg;
  int repeats = 0;
  std::vector<uint64_t> sizes;
  CorpusConfig corpus;
  bool seeds_given = false;
  const char* data_env = std::getenv("CSRBF_SHARED_DATA_DIR");
  corpus.data_dir = data_env && *data_env ? data_env : "../shared/data";
  while (!args.Done()) {
    const std::string a = args.Next();
    if (a == "-h" || a == "--help") {
      Help();
      return 0;
    } else if (a == "-o") {
      out_dir = args.Value();
    } else if (a == "--quick") {
      args.NoValue();
      cfg.quick = true;
    } else if (a == "--only") {
      for (const std::string& s : Split(args.Value())) {
        bool known = false;
        for (const char* k : kSections) known |= s == k;
        if (!known) args.Usage("unknown section '" + s + "'");
        only.insert(s);
      }
    } else if (a == "--repeats") {
      repeats = int(args.Integer(1, 100));
    } else if (a == "--scaling-sizes") {
      for (const std::string& s : Split(args.Value())) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (*end != 0 || !(v >= 100 && v <= 1.6e7)) args.Usage("bad scaling size '" + s + "'");
        sizes.push_back(uint64_t(v));
      }
    } else if (a == "--data") {
      corpus.data_dir = args.Value();
    } else if (a == "--cache") {
      corpus.cache_dir = args.Value();
    } else if (a == "--random-seeds") {
      corpus.random_seeds = int(args.Integer(1, 100));
      seeds_given = true;
    } else if (a == "--metric-threads") {
      corpus.threads = int(args.Integer(1, 64));
    } else if (a == "--models") {
      for (const std::string& s : Split(args.Value())) corpus.models.insert(s);
    } else if (a == "--sizes") {
      for (const std::string& s : Split(args.Value())) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (*end != 0 || !(v > 0 && v <= 1e7) || (v >= 1 && v != std::floor(v)))
          args.Usage("bad corpus size '" + s + "' (a point count, or a fraction below 1)");
        corpus.sizes.push_back(v);
      }
    } else if (a == "--defaults-child") {  // hidden: one defaults measurement
      const std::string spec = args.Value();
      return RunDefaultsChild(spec, args.Value());
    } else if (a == "--scaling-child") {  // hidden: one scaling measurement
      const uint64_t n = uint64_t(args.Integer(100, 16000000));
      return RunScalingChild(n, args.Value());
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      args.Usage("unknown option " + a);
    } else {
      models.push_back(a);
    }
  }
  if (out_dir.empty()) args.Usage("-o DIR is required");
  if (cfg.quick && !models.empty()) args.Usage("--quick uses its own generated model");
  cfg.repeats = repeats ? repeats : (cfg.quick ? 2 : 3);
  cfg.scaling_sizes = !sizes.empty() ? sizes
                      : cfg.quick    ? std::vector<uint64_t>{2000, 10000}
                                     : std::vector<uint64_t>{10000, 100000, 1000000, 10000000};
  cfg.self_exe = SelfExe(argv[0]);
  corpus.quick = cfg.quick;
  if (cfg.quick && !seeds_given) corpus.random_seeds = 2;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  cfg.work_dir = out_dir + "/scratch";
  std::filesystem::create_directories(cfg.work_dir, ec);
  if (!corpus.cache_dir.empty()) std::filesystem::create_directories(corpus.cache_dir, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create %s%s%s: %s\n", kTool, cfg.work_dir.c_str(),
                 corpus.cache_dir.empty() ? "" : " or ", corpus.cache_dir.c_str(), ec.message().c_str());
    return tools::kExitError;
  }
  auto want = [&](const char* s) { return only.empty() || only.count(s) > 0; };

  std::string command = "csrbf-bench";
  for (int i = 1; i < argc; ++i) command += " " + ShellQuote(argv[i]);
  Report report(out_dir);
  int failures = 0;
  auto check = [&](const Status& s) {
    if (!s.ok()) {
      std::fprintf(stderr, "%s: %s\n", kTool, s.ToString().c_str());
      ++failures;
    }
  };

  struct Input {
    std::string spec, mesh_path;
  };
  std::vector<Input> inputs;
  if (cfg.quick) inputs.push_back({"generated:torus-3000", ""});
  else if (models.empty()) inputs.push_back({"builtin:torus", ""});
  for (const std::string& m : models)
    inputs.push_back({m, m.rfind("builtin:", 0) == 0 ? "" : m});

  const bool per_model = want("kernels") || want("cost") || want("subsamplers") || want("rate") ||
                         want("timings") || want("coefficients") || want("renders");
  std::string model_lines;
  if (per_model) {
    for (const Input& in : inputs) {
      std::fprintf(stderr, "%s: loading %s and estimating curvature\n", kTool, in.spec.c_str());
      Result<Model> m = Status(ErrorCode::kInvalidArgument, "");
      if (in.spec == "generated:torus-3000") {
        std::vector<Vec3> p, n;
        GenerateTorus(3000, &p, &n);
        m = MakeModel("torus-3000", in.spec, std::move(p), std::move(n));
      } else {
        m = LoadModel(in.spec);
      }
      if (!m.ok()) {
        std::fprintf(stderr, "%s: %s: %s\n", kTool, in.spec.c_str(), m.status().ToString().c_str());
        ++failures;
        continue;
      }
      model_lines += "- `" + in.spec + "`: " + std::to_string(m->positions.size()) + " points\n";
      struct Step {
        const char* id;
        std::function<Status()> run;
      };
      const Step steps[] = {
          {"kernels", [&] { return RunKernels(*m, cfg, &report); }},
          {"cost", [&] { return RunCostHistogram(*m, cfg, &report); }},
          {"subsamplers", [&] { return RunSubsamplers(*m, in.mesh_path, cfg, &report); }},
          {"rate", [&] { return RunRateDistortion(*m, cfg, &report); }},
          {"timings", [&] { return RunTimings(*m, cfg, &report); }},
          {"coefficients", [&] { return RunCoefficientCoders(*m, cfg, &report); }},
          {"renders", [&] { return RunRenders(*m, in.mesh_path, cfg, &report); }},
      };
      for (const Step& s : steps) {
        if (!want(s.id)) continue;
        std::fprintf(stderr, "%s: %s: %s\n", kTool, m->name.c_str(), s.id);
        check(s.run());
        check(report.FlushSection());
      }
    }
  }
  if (want("scaling")) {
    std::fprintf(stderr, "%s: scaling\n", kTool);
    check(RunScaling(cfg, &report));
  }
  if (want("defaults")) {
    std::fprintf(stderr, "%s: defaults\n", kTool);
    std::vector<std::string> specs;
    for (const Input& in : inputs) specs.push_back(in.spec);
    check(RunEncoderDefaults(specs, cfg, &report));
  }
  if (want("predicted")) {
    std::fprintf(stderr, "%s: predicted\n", kTool);
    std::vector<std::string> specs;
    for (const Input& in : inputs) specs.push_back(in.spec);
    check(RunPredictedCoefficients(specs, cfg, &report));
  }
  if (want("corpus") || want("rd")) {
    std::fprintf(stderr, "%s: corpus\n", kTool);
    check(RunCorpusSections(cfg, corpus, want("corpus"), want("rd"), &report, &model_lines));
  }
  std::string pre = "# libcsrbfcodec benchmarks\n\n";
  pre += "Generated by csrbf-bench " + std::string(tools::kLibraryVersion) + " with\n\n    " +
         command + "\n\n";
  pre += "Inputs:\n\n" + (model_lines.empty() ? std::string("- (none)\n") : model_lines) + "\n";
  pre += "Machine:\n\n" + DescribeMachine() + "\n";
  check(report.Finish(pre));
  std::filesystem::remove_all(cfg.work_dir, ec);
  std::fprintf(stderr, "%s: wrote %s/BENCHMARKS.md\n", kTool, out_dir.c_str());
  return failures ? tools::kExitError : 0;
}
