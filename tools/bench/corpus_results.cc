#include "tools/bench/corpus_results.h"

#include "tools/bench/corpus_cache.h"
#include "tools/bench/sections.h"

#include <cmath>
#include <cstdio>

namespace csrbf::bench {

std::vector<CodingSetting> RateSettings(bool quick) {
  const CodingSetting c12{"C12", 12, 4, 12};
  if (quick) return {c12};
  // The defaults before issue 17's least squares and 4-bit normals, measured
  // in the same run for the before/after comparison.
  return {c12, {"interpolate N8 C16", 12, 8, 16, FitMethod::kInterpolate}};
}

CodingSetting CombinedCheapSetting() { return {"V11 C12", 11, 4, 12}; }

ModelResults MeasureCorpusModel(const CorpusEntry& entry, const CorpusConfig& config,
                                const std::string& work_dir, bool corpus, bool rd) {
  ModelResults res;
  res.entry = entry;
  std::fprintf(stderr, "csrbf-bench: corpus: loading %s\n", entry.source.c_str());
  auto model = LoadCorpusModel(entry, config);
  if (!model.ok()) {
    res.error = model.status().ToString();
    return res;
  }
  res.points = model->positions.size();
  res.triangles = model->triangles.size();
  res.peak = model->peak;
  ModelRun run(*model, config, work_dir);
  res.mesh_resolution = run.metric().mesh_resolution;
  res.reverse_samples = run.metric().reverse_samples;
  res.sizes = CorpusSizes(res.points, config);
  if (corpus) {
    for (const CorpusSize& s : res.sizes) {
      res.corpus.push_back(run.Ours(s));
      for (int seed = 1; seed <= config.random_seeds; ++seed)
        res.corpus.push_back(run.Random(s, uint32_t(seed)));
      res.corpus.push_back(run.Decimated(s));
    }
  }
  if (rd) {
    const std::vector<CorpusSize> curve = CurveSizes(res.points, config);
    for (const CorpusSize& s : curve) res.ours.push_back(run.Ours(s));
    if (!res.sizes.empty()) {
      const CorpusSize& mid = res.sizes[res.sizes.size() / 2];
      for (const CodingSetting& c : RateSettings(config.quick)) res.settings.push_back(run.Ours(mid, c));
    }
    // The combined setting at the middle size.
    if (!res.sizes.empty()) res.cheap.push_back(run.Ours(res.sizes[res.sizes.size() / 2], CombinedCheapSetting()));
    res.draco = run.DracoMeshes(&res.draco_note);
  }
  return res;
}

Status RunCorpusSections(const BenchConfig& c, const CorpusConfig& cc, bool corpus, bool rd,
                         Report* r, std::string* inputs) {
  std::vector<std::string> missing;
  const std::vector<CorpusEntry> entries = ListCorpus(cc, &missing);
  std::vector<ModelResults> results;
  const std::string key = CacheKey(cc, corpus, rd);
  for (const CorpusEntry& e : entries) {
    const std::string saved = cc.cache_dir.empty() ? "" : cc.cache_dir + "/" + e.name + ".tsv";
    Result<ModelResults> cached = Status(ErrorCode::kIoError, "no cache");
    if (!saved.empty()) cached = LoadModelResults(saved, key);
    if (cached.ok()) {
      std::fprintf(stderr, "csrbf-bench: corpus: %s from %s\n", e.name.c_str(), saved.c_str());
      results.push_back(std::move(*cached));
    } else {
      results.push_back(MeasureCorpusModel(e, cc, c.work_dir, corpus, rd));
      if (!saved.empty()) CSRBF_RETURN_IF_ERROR(SaveModelResults(saved, key, results.back()));
    }
    const ModelResults& m = results.back();
    *inputs += "- corpus `" + e.source + "`: " +
               (m.error.empty() ? std::to_string(m.points) + " points, " +
                                      std::to_string(m.triangles) + " triangles"
                                : "failed: " + m.error) +
               "\n";
  }
  for (const std::string& s : missing) *inputs += "- corpus: " + s + "\n";
  if (corpus) {
    CSRBF_RETURN_IF_ERROR(WriteCorpusSection(results, r));
    CSRBF_RETURN_IF_ERROR(r->FlushSection());
  }
  if (rd) {
    CSRBF_RETURN_IF_ERROR(WriteRateSection(results, r));
    CSRBF_RETURN_IF_ERROR(r->FlushSection());
  }
  return Status::Ok();
}

std::string Db(double v) { return std::isfinite(v) ? FormatNumber(v, 2) : ""; }

std::string Percent(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace csrbf::bench
