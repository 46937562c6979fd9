#ifndef CSRBF_TOOLS_VERSION_H_
#define CSRBF_TOOLS_VERSION_H_

#include <cstdio>

#include "csrbf/status.h"
#include "tools/common/args.h"

namespace csrbf::tools {

inline constexpr char kLibraryVersion[] = "0.1.0";

// Prints "tool: <error>" on one line and returns the runtime-error exit code.
inline int Fail(const char* tool, const Status& s) {
  std::fprintf(stderr, "%s: %s\n", tool, s.ToString().c_str());
  return kExitError;
}

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_VERSION_H_
