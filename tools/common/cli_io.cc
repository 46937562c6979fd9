#include "tools/common/cli_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <new>
#include <string>

#include "tools/common/output_files.h"

namespace csrbf::tools {
namespace {

Status IoError(const std::string& path, const std::string& what) {
  return Status(ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno));
}

// Reads `path` ("-": standard input) in pieces and hands each to `sink`,
// stopping at the end of the input or at the first error, the sink's
// included. Never seeks, so any readable file works.
Status ReadInPieces(const std::string& path, const std::function<Status(ByteView)>& sink) {
  const bool is_stdin = path == "-";
  const std::string name = is_stdin ? "standard input" : path;
  const int fd = is_stdin ? STDIN_FILENO : open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError(name, "cannot open");
  struct stat st;
  Status s;
  if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) s = Status(ErrorCode::kIoError, name + ": is a directory");
  uint8_t buf[1 << 16];
  while (s.ok()) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      s = IoError(name, "read failed");
    } else if (n == 0) {
      break;
    } else {
      s = sink(ByteView(buf, size_t(n)));
    }
  }
  if (!is_stdin) close(fd);
  return s;
}

}  // namespace

Result<DecodedFile> DecodeInput(const std::string& path, Bytes* copy) {
  StreamDecoder decoder;
  uint64_t total = 0;
  Status decoding;  // the decoder's error, which is about the contents
  Status read = ReadInPieces(path, [&](ByteView piece) {
    total += piece.size();
    if (total > kMaxCsrbfInputBytes)
      return Status(ErrorCode::kLimitExceeded,
                    "more than " + std::to_string(kMaxCsrbfInputBytes) +
                        " bytes, more than a .csrbf file can hold (spec §3.1)",
                    kMaxCsrbfInputBytes);
    if (copy) copy->insert(copy->end(), piece.begin(), piece.end());
    decoding = decoder.Push(piece);
    return decoding;
  });
  if (read.ok()) decoding = decoder.Finish();
  const std::string name = path == "-" ? "standard input" : path;
  if (!decoding.ok()) return decoding.WithContext(name);
  if (!read.ok()) return read.code() == ErrorCode::kIoError ? read : read.WithContext(name);
  return decoder.TakeResult();
}

int RunTool(const char* tool, int (*run)(int, char**), int argc, char** argv) {
  signal(SIGPIPE, SIG_IGN);
  signal(SIGXFSZ, SIG_IGN);
  InstallOutputCleanup();
  // What the tools print to standard output (reports, JSON, --help) fits in
  // this buffer, so a failure surfaces at the final flush with its reason.
  static char stdout_buffer[1 << 20];
  if (!isatty(STDOUT_FILENO)) std::setvbuf(stdout, stdout_buffer, _IOFBF, sizeof stdout_buffer);
  int code;
  try {
    code = run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory\n", tool);
    code = 1;
  }
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || std::fclose(stdout) != 0) {
    std::fprintf(stderr, "%s: cannot write standard output%s%s\n", tool, errno ? ": " : "",
                 errno ? std::strerror(errno) : "");
    if (code == 0) code = 1;
  }
  return code;
}

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace csrbf::tools
