// How csrbf-enc reports a run: the one-screen summary, the --json object
// (same keys as csrbf-info --json, plus the encoder's figures and timings),
// and the progress bar on a terminal.
#ifndef CSRBF_TOOLS_ENCODE_REPORT_H_
#define CSRBF_TOOLS_ENCODE_REPORT_H_

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "csrbf/encoder.h"

namespace csrbf::tools {

std::string EncodeReportJson(const EncodeReport& r, const EncodeOptions& opt);
void PrintEncodeSummary(FILE* out, const EncodeReport& r, const std::string& output, bool verbose);

// What the input screening found and did (outliers, inverted normals), one
// sentence each, for stderr; empty when there is nothing to say.
std::vector<std::string> ScreeningWarnings(const EncodeReport& r);

// Progress on stderr: a one-line bar redrawn in place (kBar), one line
// "TOOL: [  12.3 s] stage" as each stage starts (kLines), or nothing.
class Progress {
 public:
  enum class Mode { kOff, kBar, kLines };
  // -q: nothing; -v: lines, whatever stderr is (a log file keeps them);
  // otherwise the bar on a terminal.
  static Mode ModeFor(bool quiet, bool verbose, bool stderr_is_terminal);
  Progress(Mode mode, const char* tool) : mode_(mode), tool_(tool) {}
  // The callback for EncodeOptions::progress (null for kOff). Starts the
  // clock of the lines.
  std::function<void(const char*, double)> Callback();
  void Clear();

 private:
  Mode mode_;
  const char* tool_;
  bool drawn_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_ENCODE_REPORT_H_
