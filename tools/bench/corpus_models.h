// The model corpus of the `corpus` and `rd` sections: every PLY in the
// shared data folder plus the generated shapes with known traits
// (tools/common/builtin_shapes.h), and the point counts each is measured at.
#ifndef CSRBF_TOOLS_BENCH_CORPUS_MODELS_H_
#define CSRBF_TOOLS_BENCH_CORPUS_MODELS_H_

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::bench {

struct CorpusConfig {
  std::string data_dir;          // the PLY folder ("" or missing: generated shapes only)
  std::set<std::string> models;  // names to run (empty: all)
  // Point counts (>= 1) or fractions of the model (< 1) replacing the
  // defaults of CorpusSizes (empty: the defaults).
  std::vector<double> sizes;
  bool quick = false;            // two small generated shapes, coarse metric
  int threads = 2;               // for the exact metric
  // Uniform random subsets per size, seeds 1..random_seeds: one draw is a
  // noisy baseline on a small model (cow at 290 points: 44.8 to 47.8 dB on
  // the paper's figure over 20 seeds), so the summary compares with their
  // median.
  int random_seeds = 5;
  std::string cache_dir;         // per-model results saved and reused (corpus_cache.h)
};

struct CorpusEntry {
  std::string name;    // "bunny", "adaptive"
  std::string source;  // a PLY path, or "builtin:NAME"
  std::string traits;  // one line for the report
};

// The corpus in report order (PLY files by name, then the generated
// shapes), filtered by config.models; `missing` gets a line for a data
// folder that cannot be read and for each requested name that is unknown.
std::vector<CorpusEntry> ListCorpus(const CorpusConfig& config, std::vector<std::string>* missing);

struct CorpusModel {
  CorpusEntry entry;
  std::vector<Vec3> positions, normals;
  std::vector<std::array<uint32_t, 3>> triangles;  // the input's faces (may be empty)
  double peak = 0;  // bounding-box diagonal of positions: every PSNR's peak
};
Result<CorpusModel> LoadCorpusModel(const CorpusEntry& entry, const CorpusConfig& config);

// A point count with the label the tables show ("2k" or "10%").
struct CorpusSize {
  uint32_t points = 0;
  std::string label;
};
// The corpus table's sizes: 2,000 / 5,000 / 10,000 points, or 10% / 25% /
// 50% of a model of fewer than 20,000 points (quick: 10% / 25%).
std::vector<CorpusSize> CorpusSizes(size_t model_points, const CorpusConfig& config);
// Our rate-distortion curve's point counts: the corpus sizes plus 1,000
// (5% of a small model); quick: the corpus sizes.
std::vector<CorpusSize> CurveSizes(size_t model_points, const CorpusConfig& config);
// The vertex counts the Draco-mesh frontier decimates to: 1,000 / 2,000 /
// 3,500 / 5,000 / 10,000 (5% / 10% / 17.5% / 25% / 50% of a small model),
// never the whole model.
std::vector<uint32_t> FrontierTargets(size_t model_points, const CorpusConfig& config);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_CORPUS_MODELS_H_
