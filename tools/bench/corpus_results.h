// What the `corpus` and `rd` sections measure per model (corpus_measure.h),
// collected while each model is loaded and written out as sections once all
// models are done, so each section is one table over the whole corpus.
#ifndef CSRBF_TOOLS_BENCH_CORPUS_RESULTS_H_
#define CSRBF_TOOLS_BENCH_CORPUS_RESULTS_H_

#include <string>
#include <vector>

#include "csrbf/status.h"
#include "tools/bench/corpus_measure.h"
#include "tools/bench/corpus_models.h"
#include "tools/bench/report.h"

namespace csrbf::bench {

struct ModelResults {
  CorpusEntry entry;
  std::string error;  // the model could not be loaded
  size_t points = 0, triangles = 0;
  double peak = 0;
  int mesh_resolution = 0;
  uint64_t reverse_samples = 0;
  std::vector<CorpusSize> sizes;          // the corpus table's
  std::vector<MeasuredSurface> corpus;    // per size: ours, uniform random per seed, quadric decimation
  std::vector<MeasuredSurface> ours;      // rd: defaults at every curve size
  std::vector<MeasuredSurface> settings;  // rd: other coding settings at the middle size
  std::vector<MeasuredSurface> cheap;     // rd: the combined cheaper setting at the middle size
  std::vector<MeasuredSurface> draco;     // rd: the Draco-mesh points
  std::string draco_note;
};

// The other coding settings of the rd section, and the combined cheaper one.
std::vector<CodingSetting> RateSettings(bool quick);
CodingSetting CombinedCheapSetting();

// Loads the model and measures what the wanted sections need.
ModelResults MeasureCorpusModel(const CorpusEntry& entry, const CorpusConfig& config,
                                const std::string& work_dir, bool corpus, bool rd);

Status WriteCorpusSection(const std::vector<ModelResults>& results, Report* r);
Status WriteRateSection(const std::vector<ModelResults>& results, Report* r);

// Cells shared by both sections' tables.
std::string Db(double v);            // 2 decimals, "" for NaN
std::string Percent(double v);       // 3 significant digits

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_CORPUS_RESULTS_H_
