// Runs the real tool binaries as a user would (paths from CMake:
// CSRBF_ENC/DEC/INFO), capturing exit code, stdout and stderr; each test gets
// its own scratch directory. Shared by the tools_tests files.
#ifndef CSRBF_TESTS_TOOLS_CLI_HARNESS_H_
#define CSRBF_TESTS_TOOLS_CLI_HARNESS_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace csrbf {

namespace fs = std::filesystem;

// Shell prefix that caps a command's address space at 2 GiB, far less than
// an unbounded read would take; empty under AddressSanitizer, whose shadow
// memory needs more address space than that.
#if defined(__SANITIZE_ADDRESS__)
inline const std::string kMemoryLimit = "";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline const std::string kMemoryLimit = "";
#else
inline const std::string kMemoryLimit = "ulimit -v 2097152; ";
#endif
#else
inline const std::string kMemoryLimit = "ulimit -v 2097152; ";
#endif

struct CmdResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command line, capturing stdout and stderr.
inline CmdResult Sh(const std::string& cmd) {
  static int counter = 0;
  fs::path err_file = fs::temp_directory_path() / ("csrbf_cli_err_" + std::to_string(getpid()) + "_" +
                                                   std::to_string(counter++));
  std::string full = "(" + cmd + ") 2>" + err_file.string();
  CmdResult r;
  FILE* p = popen(full.c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  fs::remove(err_file);
  return r;
}

// Runs `script` with bash (for pipes, <(...), ulimit and PIPESTATUS) under a
// 120 s timeout.
inline CmdResult Bash(const std::string& script) {
  std::string quoted = "'";
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  return Sh("timeout 120 bash -c " + quoted);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("csrbf_cli_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const char* name) const { return (dir_ / name).string(); }
  static std::string Enc() { return CSRBF_ENC; }
  static std::string Dec() { return CSRBF_DEC; }
  static std::string Info() { return CSRBF_INFO; }
  static int Lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }
  fs::path dir_;
};

}  // namespace csrbf

#endif  // CSRBF_TESTS_TOOLS_CLI_HARNESS_H_
