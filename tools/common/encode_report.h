// How csrbf-enc reports a run: the one-screen summary, the --json object
// (same keys as csrbf-info --json, plus the encoder's figures and timings),
// and the progress bar on a terminal.
#ifndef CSRBF_TOOLS_ENCODE_REPORT_H_
#define CSRBF_TOOLS_ENCODE_REPORT_H_

#include <cstdio>
#include <functional>
#include <string>

#include "csrbf/encoder.h"

namespace csrbf::tools {

std::string EncodeReportJson(const EncodeReport& r, const EncodeOptions& opt);
void PrintEncodeSummary(FILE* out, const EncodeReport& r, const std::string& output, bool verbose);

// A one-line progress bar on stderr, drawn only when `enabled` (stderr is a
// terminal and the tool is not quiet).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  std::function<void(const char*, double)> Callback();
  void Clear();

 private:
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_ENCODE_REPORT_H_
