// Per-model results of the corpus sections saved as text (csrbf-bench
// --cache DIR), so that an interrupted run resumes where it stopped and
// several processes (--models subsets, one --cache) can share the work; a
// final run over all models then only writes the sections. A saved model is
// reused only when it was measured with the same `key` (sizes, quick, the
// sections measured); delete the folder to measure again after changing
// the code.
#ifndef CSRBF_TOOLS_BENCH_CORPUS_CACHE_H_
#define CSRBF_TOOLS_BENCH_CORPUS_CACHE_H_

#include <string>

#include "csrbf/status.h"
#include "tools/bench/corpus_results.h"

namespace csrbf::bench {

// What the results depend on besides the model and the code.
std::string CacheKey(const CorpusConfig& config, bool corpus, bool rd);

// Writes `r` to `path` (through a temporary file renamed into place, so a
// concurrent reader never sees half a file).
Status SaveModelResults(const std::string& path, const std::string& key, const ModelResults& r);
// kNotFound-like kIoError when absent, kCorrupt when unreadable, and
// kInvalidArgument when saved under another key.
Result<ModelResults> LoadModelResults(const std::string& path, const std::string& key);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_CORPUS_CACHE_H_
