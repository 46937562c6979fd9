// Running the baseline tools (draco_encoder, zstd, xz, 7z) and csrbf-bench's
// own per-size child processes, with wall time and the child's peak resident
// memory (wait4 rusage, so each child is measured alone).
#ifndef CSRBF_TOOLS_BENCH_SUBPROCESS_H_
#define CSRBF_TOOLS_BENCH_SUBPROCESS_H_

#include <string>
#include <vector>

#include "csrbf/status.h"

namespace csrbf::bench {

struct ProcessResult {
  int exit_code = -1;       // -1 when killed by a signal
  double seconds = 0;       // wall clock, fork to reap
  long max_rss_kb = 0;      // the child's peak RSS
  double cpu_seconds = 0;   // the child's user + system CPU time
  std::string output;       // stdout (when captured)
};

// Runs argv[0] (looked up in PATH) with argv, stdin from /dev/null, stderr
// discarded, stdout captured into `output` when `capture_stdout` and
// discarded otherwise. kIoError when the process cannot be started; a nonzero
// exit is reported in exit_code, not as an error.
Result<ProcessResult> RunProcess(const std::vector<std::string>& argv, bool capture_stdout);

// The full path of `name` in PATH, or "" when absent.
std::string FindProgram(const std::string& name);

// Size of a file in bytes, or -1.
long long FileSize(const std::string& path);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_SUBPROCESS_H_
