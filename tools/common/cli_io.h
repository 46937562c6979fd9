// Input and process plumbing shared by the tools: "-" for standard input,
// inputs read as streams in pieces (pipes, FIFOs, devices and /dev/fd/N work
// like files, and an endless or hostile stream fails at once instead of
// filling memory), and one way to run a tool so that signals, a full disk, a
// closed pipe or exhausted memory end it with a message and exit status 1.
// Output files: tools/common/output_files.h.
#ifndef CSRBF_TOOLS_CLI_IO_H_
#define CSRBF_TOOLS_CLI_IO_H_

#include <cstdint>
#include <string>

#include "csrbf/bytes.h"
#include "csrbf/decoder.h"
#include "csrbf/status.h"

namespace csrbf::tools {

// The largest .csrbf input the tools accept: the preamble, HEAD and the four
// stream chunks at the format's largest payload (2^30 bytes each, spec
// §3.1-§3.3), DONE, and 1 GiB of optional chunks (which the format does not
// bound): about 6 GiB.
inline constexpr uint64_t kMaxCsrbfInputBytes = 12 + 7 * 12 + 6 * (uint64_t{1} << 30);

// Decodes a .csrbf file ("-" for standard input) by pushing it into the
// library's StreamDecoder as it is read: the preamble is checked as soon as
// its first bytes arrive (spec §2.1), every chunk length before its payload
// is buffered (spec §3.1), the decoder holds at most one chunk, and reading
// stops at the first error (so `csrbf-dec /dev/zero` fails at byte 0).
// `copy`, when given, receives every byte read (for csrbf-info's chunk list).
// Errors name the path; kLimitExceeded past kMaxCsrbfInputBytes.
Result<DecodedFile> DecodeInput(const std::string& path, Bytes* copy = nullptr);

// Runs a tool's main: a closed pipe (SIGPIPE) and a file-size limit
// (SIGXFSZ) become write errors with a message instead of a silent death;
// SIGINT, SIGTERM and SIGHUP remove temporary outputs; std::bad_alloc is
// "out of memory", exit 1; and standard output is flushed and closed at the
// end, so a failed write there (`> /dev/full`) is an error, exit 1.
int RunTool(const char* tool, int (*run)(int, char**), int argc, char** argv);

bool StderrIsTerminal();

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_CLI_IO_H_
