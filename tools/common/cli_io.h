// File handling shared by the tools: "-" for stdin/stdout, refusal to
// overwrite without -f, and atomic output (a temporary file renamed at the
// end, removed on error or Ctrl-C), so no half-written output is ever left.
#ifndef CSRBF_TOOLS_CLI_IO_H_
#define CSRBF_TOOLS_CLI_IO_H_

#include <string>

#include "csrbf/bytes.h"
#include "csrbf/status.h"

namespace csrbf::tools {

// Reads a whole file, or standard input for "-". kIoError naming the path.
Result<Bytes> ReadInput(const std::string& path);

// Writes `data` to `path` (standard output for "-"). Refuses to replace an
// existing file unless `force`. Writes `path.tmp-<pid>` first and renames it,
// so the destination is either untouched or complete.
Status WriteOutput(const std::string& path, ByteView data, bool force);

// Checks early (before long work) that `path` may be written: not existing or
// `force`, and "-" always. Returns kIoError with the reason.
Status CheckWritable(const std::string& path, bool force);

// Installs SIGINT/SIGTERM handlers that remove a pending temporary output.
void InstallInterruptCleanup();

bool StderrIsTerminal();

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_CLI_IO_H_
