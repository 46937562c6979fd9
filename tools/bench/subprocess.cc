#include "tools/bench/subprocess.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace csrbf::bench {

std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    std::string dir = p.substr(start, end - start);
    if (!dir.empty()) {
      std::string full = dir + "/" + name;
      if (access(full.c_str(), X_OK) == 0) return full;
    }
    start = end + 1;
  }
  return "";
}

long long FileSize(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return -1;
  return (long long)st.st_size;
}

Result<ProcessResult> RunProcess(const std::vector<std::string>& argv, bool capture_stdout) {
  if (argv.empty()) return Status(ErrorCode::kInvalidArgument, "RunProcess: empty argv");
  const std::string exe = FindProgram(argv[0]);
  if (exe.empty()) return Status(ErrorCode::kIoError, argv[0] + ": not found in PATH");
  int pipefd[2] = {-1, -1};
  if (capture_stdout && pipe(pipefd) != 0)
    return Status(ErrorCode::kIoError, std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) return Status(ErrorCode::kIoError, std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDWR);
    dup2(null_fd, 0);
    dup2(null_fd, 2);
    if (capture_stdout) {
      dup2(pipefd[1], 1);
      close(pipefd[0]);
      close(pipefd[1]);
    } else {
      dup2(null_fd, 1);
    }
    execv(exe.c_str(), args.data());
    _exit(127);
  }
  ProcessResult r;
  if (capture_stdout) {
    close(pipefd[1]);
    char buf[4096];
    for (;;) {
      const ssize_t got = read(pipefd[0], buf, sizeof buf);
      if (got > 0) r.output.append(buf, size_t(got));
      else if (got == 0 || errno != EINTR) break;
    }
    close(pipefd[0]);
  }
  int status = 0;
  struct rusage ru;
  std::memset(&ru, 0, sizeof ru);
  while (wait4(pid, &status, 0, &ru) < 0) {
    if (errno != EINTR) return Status(ErrorCode::kIoError, std::string("wait4: ") + std::strerror(errno));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = ru.ru_maxrss;
  r.cpu_seconds = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                  1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace csrbf::bench
