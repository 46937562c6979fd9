#ifndef CSRBF_TOOLS_VERSION_H_
#define CSRBF_TOOLS_VERSION_H_

#include <cstdio>
#include <string>

#include "csrbf/container.h"
#include "csrbf/status.h"
#include "tools/common/args.h"

namespace csrbf::tools {

inline constexpr char kLibraryVersion[] = "0.1.0";

// The two options every tool shares: -h/--help prints `help` to stdout and
// --version one line, "<tool> <library version> (format <major>.<minor>)",
// the newest format the tool reads and writes. True when `a` was one of them;
// the tool then exits with status 0.
inline bool PrintedHelpOrVersion(const std::string& a, const char* tool, const char* help) {
  if (a == "-h" || a == "--help") {
    std::fputs(help, stdout);
    return true;
  }
  if (a == "--version") {
    std::printf("%s %s (format %d.%d)\n", tool, kLibraryVersion, kFormatMajor, kFormatMinor);
    return true;
  }
  return false;
}

// Prints "tool: <error>" on one line and returns the runtime-error exit code.
inline int Fail(const char* tool, const Status& s) {
  std::fprintf(stderr, "%s: %s\n", tool, s.ToString().c_str());
  return kExitError;
}

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_VERSION_H_
