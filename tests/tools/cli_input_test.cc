// The tools' inputs as streams (issue 14, items 4 and 12): endless or hostile
// streams, devices, directories, FIFOs and process substitution. Each must
// give a result or one clear line and exit 1, at once, without the memory
// running out (under kMemoryLimit an unbounded read dies of bad_alloc, exit
// 134).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/tools/cli_harness.h"

namespace csrbf {
namespace {

class CliInput : public Cli {
 protected:
  // A small valid .csrbf file.
  std::string Csrbf() {
    const std::string f = P("s.csrbf");
    if (!fs::exists(f)) {
      CmdResult e = Sh(Enc() + " builtin:sphere -q -o " + f + " --points 200");
      EXPECT_EQ(e.exit_code, 0) << e.err;
    }
    return f;
  }
  // An ASCII PLY of a small sphere patch with colours.
  std::string Ply() {
    const std::string f = P("colours.ply");
    std::ofstream o(f);
    o << "ply\nformat ascii 1.0\nelement vertex 400\nproperty float x\nproperty float y\n"
         "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float intensity\n"
         "end_header\n";
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) {
        const double th = 0.3 + 0.06 * i, ph = 0.06 * j;
        const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
        o << x << " " << y << " " << z << " " << x << " " << y << " " << z << " 10 20 30 0.5\n";
      }
    return f;
  }
};

TEST_F(CliInput, EndlessNonCsrbfStreamsFailAtOnce) {
  for (const std::string& script :
       {Dec() + " /dev/zero -o " + P("z.ply"), "yes | " + Info() + " -",
        "cat /dev/urandom | " + Dec() + " - -o " + P("z.ply"), Info() + " /dev/zero"}) {
    CmdResult r = Bash(kMemoryLimit + script);
    EXPECT_EQ(r.exit_code, 1) << script << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << script << "\n" << r.err;
    EXPECT_NE(r.err.find("bad magic"), std::string::npos) << script << "\n" << r.err;
    EXPECT_NE(r.err.find("at byte 0"), std::string::npos) << script << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(P("z.ply")));
}

TEST_F(CliInput, AValidFileFollowedByAnEndlessStreamFailsAtItsEnd) {
  const std::string f = Csrbf();
  const uintmax_t size = fs::file_size(f);
  CmdResult r = Bash(kMemoryLimit + "cat " + f + " /dev/zero | " + Dec() + " - -o " + P("o.ply"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("trailing data"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at byte " + std::to_string(size)), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(P("o.ply")));
  // The same file alone, through a pipe, decodes.
  CmdResult ok = Bash("cat " + f + " | " + Info() + " - --json");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("\"file_bytes\":" + std::to_string(size)), std::string::npos) << ok.out;
}

TEST_F(CliInput, DirectoriesAreRefused) {
  for (const std::string& cmd : {Enc() + " " + dir_.string() + " -o " + P("o.csrbf"),
                                 Dec() + " " + dir_.string() + " -o " + P("o.ply"),
                                 Info() + " " + dir_.string(),
                                 Dec() + " - -o " + P("o.ply") + " < " + dir_.string()}) {
    CmdResult r = Bash(kMemoryLimit + cmd);
    EXPECT_EQ(r.exit_code, 1) << cmd << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("directory"), std::string::npos) << cmd << "\n" << r.err;
  }
}

TEST_F(CliInput, EndlessNonPlyStreamsFailAtOnce) {
  for (const std::string& script : {"yes | " + Enc() + " - -o " + P("o.csrbf"),
                                    Enc() + " /dev/zero -o " + P("o.csrbf"),
                                    Dec() + " " + Csrbf() + " --eval /dev/zero -o " + P("o.ply")}) {
    CmdResult r = Bash(kMemoryLimit + script);
    EXPECT_EQ(r.exit_code, 1) << script << "\n" << r.err;
    EXPECT_NE(r.err.find("not a PLY"), std::string::npos) << script << "\n" << r.err;
  }
  // A PLY header, then lines forever: stops at the first line past the last vertex.
  CmdResult r = Bash(kMemoryLimit + "(head -n 14 " + Ply() + "; yes '0 0 1 0 0 1 1 2 3 0.5') | " + Enc() +
                     " - -o " + P("o.csrbf"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("line 415"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("after the last element"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(P("o.csrbf")));
}

TEST_F(CliInput, NonSeekableInputIsReadAsAStream) {
  const std::string ply = Ply();
  for (const std::string& script :
       {Enc() + " <(cat " + ply + ") -q -o " + P("a.csrbf") + " --points 100",
        "cat " + ply + " | " + Enc() + " - -q -o " + P("b.csrbf") + " --points 100",
        Dec() + " <(cat " + Csrbf() + ") -q -o " + P("c.ply"),
        Dec() + " " + Csrbf() + " --eval <(cat " + ply + ") -q -o " + P("d.ply")}) {
    CmdResult r = Bash(script);
    EXPECT_EQ(r.exit_code, 0) << script << "\n" << r.err;
    EXPECT_EQ(r.err, "") << script;
  }
  EXPECT_TRUE(fs::exists(P("a.csrbf")));
  EXPECT_EQ(fs::file_size(P("a.csrbf")), fs::file_size(P("b.csrbf")));
}

TEST_F(CliInput, DroppedVertexPropertiesAreNamedInOneLine) {
  const std::string ply = Ply();
  CmdResult r = Sh(Enc() + " " + ply + " -o " + P("o.csrbf") + " --points 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("note: ignoring vertex properties red green blue intensity (not stored in "
                       ".csrbf)\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  CmdResult q = Sh(Enc() + " " + ply + " -q -f -o " + P("o.csrbf") + " --points 100");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.err, "");
  // Nothing to say for a file of positions and normals only.
  CmdResult plain = Sh(Enc() + " builtin:sphere -f -o " + P("o.csrbf") + " --points 100");
  EXPECT_EQ(plain.err.find("note:"), std::string::npos) << plain.err;
}

}  // namespace
}  // namespace csrbf
