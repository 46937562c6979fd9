#include "tools/common/cli_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

namespace csrbf::tools {
namespace {

// The temporary file being written, for the signal handler. A fixed buffer:
// the handler may only call async-signal-safe functions.
char g_pending_tmp[4096] = {0};

void OnSignal(int sig) {
  if (g_pending_tmp[0]) unlink(g_pending_tmp);
  signal(sig, SIG_DFL);
  raise(sig);
}

Status IoError(const std::string& path, const std::string& what) {
  return Status(ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

void InstallInterruptCleanup() {
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
}

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Result<Bytes> ReadInput(const std::string& path) {
  const bool is_stdin = path == "-";
  int fd = is_stdin ? STDIN_FILENO : open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError(path, "cannot open");
  struct stat st;
  if (!is_stdin && fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    close(fd);
    return Status(ErrorCode::kIoError, path + ": is a directory");
  }
  Bytes out;
  uint8_t buf[1 << 16];
  for (;;) {
    ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      Status s = IoError(is_stdin ? "stdin" : path, "read failed");
      if (!is_stdin) close(fd);
      return s;
    }
    if (n == 0) break;
    out.insert(out.end(), buf, buf + n);
  }
  if (!is_stdin) close(fd);
  return out;
}

Status CheckWritable(const std::string& path, bool force) {
  if (path == "-") return Status::Ok();
  struct stat st;
  if (stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return Status(ErrorCode::kIoError, path + ": is a directory");
    if (!force)
      return Status(ErrorCode::kIoError, path + ": already exists (use -f to overwrite)");
  }
  return Status::Ok();
}

static Status WriteAll(int fd, ByteView data, const std::string& name) {
  size_t done = 0;
  while (done < data.size()) {
    ssize_t n = write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return IoError(name, "write failed");
    }
    done += size_t(n);
  }
  return Status::Ok();
}

Status WriteOutput(const std::string& path, ByteView data, bool force) {
  if (path == "-") return WriteAll(STDOUT_FILENO, data, "stdout");
  CSRBF_RETURN_IF_ERROR(CheckWritable(path, force));
  std::string tmp = path + ".tmp-" + std::to_string(getpid());
  if (tmp.size() >= sizeof g_pending_tmp)
    return Status(ErrorCode::kIoError, path + ": path too long");
  std::memcpy(g_pending_tmp, tmp.c_str(), tmp.size() + 1);
  int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    g_pending_tmp[0] = 0;
    return IoError(path, "cannot create");
  }
  Status s = WriteAll(fd, data, path);
  if (s.ok() && fsync(fd) != 0) s = IoError(path, "fsync failed");
  if (close(fd) != 0 && s.ok()) s = IoError(path, "close failed");
  if (s.ok() && std::rename(tmp.c_str(), path.c_str()) != 0) s = IoError(path, "rename failed");
  if (!s.ok()) unlink(tmp.c_str());
  g_pending_tmp[0] = 0;
  return s;
}

}  // namespace csrbf::tools
