// The tools' outputs as a user meets them (issue 14, items 6 and 8): devices,
// FIFOs, /dev/stdout and links written, never replaced; sets of outputs all
// or nothing; a closed pipe and a full disk are errors with a message, exit 1.
// OutputSet's own cases are in output_files_test.cc.
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

class CliOutput : public Cli {
 protected:
  // A .csrbf file of `points` sphere points.
  std::string Csrbf(int points = 300) {
    const std::string f = P(("s" + std::to_string(points) + ".csrbf").c_str());
    if (!fs::exists(f)) {
      CmdResult e = Sh(Enc() + " builtin:sphere -q -o " + f + " --points " + std::to_string(points));
      EXPECT_EQ(e.exit_code, 0) << e.err;
    }
    return f;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
  static bool Decodes(const std::string& bytes) { return DecodeFile(AsBytes(bytes)).ok(); }
};

TEST_F(CliOutput, StdoutByNameIsWrittenNotReplaced) {
  CmdResult r = Sh(Enc() + " builtin:sphere --points 100 -o /dev/stdout -f");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Decodes(r.out)) << "stdout holds " << r.out.size() << " bytes";
  EXPECT_NE(r.err.find("PSNR"), std::string::npos) << "the summary goes to stderr: " << r.err;
  CmdResult fd = Sh(Enc() + " builtin:sphere --points 100 -q -o /dev/fd/1");
  ASSERT_EQ(fd.exit_code, 0) << fd.err;
  EXPECT_EQ(fd.out, r.out);
  struct stat st;
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(Sh(Enc() + " builtin:sphere --points 100 -q -o /dev/null -f").exit_code, 0);
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";
}

TEST_F(CliOutput, AFifoIsWrittenAndStaysAFifo) {
  ASSERT_EQ(Sh("mkfifo " + P("pipe")).exit_code, 0);
  CmdResult r = Bash("cat " + P("pipe") + " > " + P("got") + " & " + Enc() +
                     " builtin:sphere --points 100 -q -f -o " + P("pipe") + "; wait");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_fifo(P("pipe")));
  std::ifstream in(P("got"), std::ios::binary);
  EXPECT_TRUE(Decodes(std::string((std::istreambuf_iterator<char>(in)), {})));
}

TEST_F(CliOutput, ALinkIsFollowedAndAHardLinkRefused) {
  const std::string f = Csrbf();
  { std::ofstream(P("real.ply")) << "old"; }
  fs::create_symlink("real.ply", P("link.ply"));
  CmdResult r = Sh(Dec() + " " + f + " -f -o " + P("link.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(P("link.ply")));
  EXPECT_GT(fs::file_size(P("real.ply")), 1000u);
  fs::create_hard_link(P("real.ply"), P("hard.ply"));
  CmdResult h = Sh(Dec() + " " + f + " -f -o " + P("hard.ply"));
  EXPECT_EQ(h.exit_code, 1);
  EXPECT_EQ(Lines(h.err), 1) << h.err;
  EXPECT_NE(h.err.find("hard links"), std::string::npos) << h.err;
}

// One output of a set fails: none is left, and an existing file is kept.
TEST_F(CliOutput, ASetOfOutputsIsAllOrNothing) {
  const std::string f = Csrbf(100);
  CmdResult full = Sh(Dec() + " " + f + " -o " + P("p.ply") + " --centers /dev/full");
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("/dev/full"), std::string::npos) << full.err;
  EXPECT_FALSE(fs::exists(P("p.ply")));
  CmdResult missing = Sh(Dec() + " " + f + " -o " + P("p.ply") + " --centers " + P("full/c.ply"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_FALSE(fs::exists(P("p.ply")));

  // A file-size limit (ulimit -f, in KiB) that the points fit in and the
  // dump does not: the dump fails while the points are already written.
  ASSERT_EQ(Sh(Dec() + " " + f + " -q -o " + P("probe.ply") + " --dump " + P("probe.txt")).exit_code, 0);
  const uintmax_t small = fs::file_size(P("probe.ply")), big = fs::file_size(P("probe.txt"));
  fs::remove(P("probe.ply"));
  fs::remove(P("probe.txt"));
  ASSERT_LT(small, 8 * 1024u);
  ASSERT_GT(big, 16 * 1024u);
  { std::ofstream(P("old.ply")) << "old"; }
  CmdResult limited = Bash("ulimit -f 8; " + Dec() + " " + f + " -f -o " + P("old.ply") +
                           " --dump " + P("d.txt") + " --centers " + P("c.ply"));
  EXPECT_EQ(limited.exit_code, 1) << limited.err;
  EXPECT_NE(limited.err.find("d.txt"), std::string::npos) << limited.err;
  EXPECT_NE(limited.err.find("File too large"), std::string::npos) << limited.err;
  EXPECT_EQ(Names(), (std::vector<std::string>{"old.ply", "s100.csrbf"}));
  std::ifstream in(P("old.ply"));
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "old");
}

// A closed pipe is an error with a message, exit 1 (not a silent 141).
TEST_F(CliOutput, AClosedPipeIsAnErrorWithAMessage) {
  const std::string f = Csrbf(2000);
  CmdResult r = Bash(Dec() + " " + f + " --dump - | head -c 10 > /dev/null; exit ${PIPESTATUS[0]}");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("closed the pipe"), std::string::npos) << r.err;
}

// Every tool checks its last write to standard output.
TEST_F(CliOutput, AFullStdoutIsAnError) {
  const std::string f = Csrbf();
  for (const std::string& cmd :
       {Info() + " " + f, Info() + " " + f + " --json", Dec() + " " + f + " -q -o -",
        Dec() + " " + f + " --json -f -o " + P("p.ply"), Enc() + " --help",
        Enc() + " builtin:sphere --points 100 -f -o " + P("x.csrbf"), Dec() + " --version"}) {
    CmdResult r = Sh(cmd + " > /dev/full");
    EXPECT_EQ(r.exit_code, 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << cmd << "\n" << r.err;
  }
}

}  // namespace
}  // namespace csrbf
