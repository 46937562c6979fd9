// OutputSet in process (issue 14, items 6 to 8), both staging ways: what each
// kind of target gets, the planted-link attack on the temporary, the race of
// two writers, and all-or-nothing sets. The tools' side is in
// cli_output_test.cc.
#include "tools/common/output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace csrbf::tools {
namespace {

namespace fs = std::filesystem;
using Staging = OutputSet::Staging;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

class Outputs : public ::testing::TestWithParam<Staging> {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("csrbf_outputs_" + std::to_string(getpid()) + "_" + name);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const char* name) const { return (dir_ / name).string(); }
  // The names in the directory, sorted.
  std::vector<std::string> Names() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
  Status WriteSet(std::vector<std::string> paths, std::vector<std::string> data, bool force) {
    OutputSet set(force, GetParam());
    for (const std::string& p : paths) CSRBF_RETURN_IF_ERROR(set.Add(p));
    std::vector<ByteView> views;
    for (const std::string& d : data) views.push_back(AsBytes(d));
    return set.Commit(views);
  }
  fs::path dir_;
};

TEST_P(Outputs, NewAndReplacedFilesGetTheirContentsAndNothingElseIsLeft) {
  ASSERT_TRUE(WriteSet({P("a")}, {"first"}, false).ok());
  EXPECT_EQ(Slurp(P("a")), "first");
  Status again = WriteSet({P("a")}, {"second"}, false);
  EXPECT_FALSE(again.ok());
  EXPECT_NE(again.message().find("use -f"), std::string::npos) << again.ToString();
  EXPECT_EQ(Slurp(P("a")), "first");
  fs::permissions(P("a"), fs::perms(0640));
  ASSERT_TRUE(WriteSet({P("a")}, {"third"}, true).ok());
  EXPECT_EQ(Slurp(P("a")), "third");
  EXPECT_EQ(fs::status(P("a")).permissions(), fs::perms(0640)) << "a replaced file keeps its mode";
  EXPECT_EQ(Names(), std::vector<std::string>{"a"});
}

// Item 7: the old temporary "<out>.tmp-<pid>" was opened O_CREAT | O_TRUNC,
// so a link planted there redirected the write. Plant it: nothing follows it.
TEST_P(Outputs, APlantedLinkAtTheOldTemporaryNameIsNotFollowed) {
  { std::ofstream(P("victim")) << "precious"; }
  fs::create_symlink(P("victim"), dir_ / ("out.tmp-" + std::to_string(getpid())));
  ASSERT_TRUE(WriteSet({P("out")}, {"data"}, false).ok());
  EXPECT_EQ(Slurp(P("victim")), "precious");
  EXPECT_EQ(Slurp(P("out")), "data");
  EXPECT_EQ(Names().size(), 3u);  // out, victim, the planted link: no temporary left
}

// Runs `meanwhile` while a Commit is blocked writing kPipeData to the FIFO
// `fifo` (direct outputs are written after the files are staged and before
// they are named; kPipeData is larger than a pipe holds, so the write cannot
// finish before the FIFO is drained), then drains the FIFO.
const std::string kPipeData(1 << 20, 'p');

std::thread WhileCommitting(const std::string& fifo, std::function<void()> meanwhile) {
  return std::thread([fifo, meanwhile] {
    std::ifstream in(fifo, std::ios::binary);  // waits for the writer
    meanwhile();
    std::string rest((std::istreambuf_iterator<char>(in)), {});
  });
}

// Item 8: another writer creates the file after every check, while this one
// is being written. The no-replace naming refuses to overwrite it.
TEST_P(Outputs, AFileCreatedMeanwhileIsNeverReplaced) {
  ASSERT_EQ(mkfifo(P("fifo").c_str(), 0600), 0);
  OutputSet set(false, GetParam());
  ASSERT_TRUE(set.Add(P("out")).ok());
  ASSERT_TRUE(set.Add(P("fifo")).ok());
  std::thread other = WhileCommitting(P("fifo"), [&] {
    std::ofstream(P("out")) << "the other writer's";
  });
  const ByteView data[] = {AsBytes("mine"), AsBytes(kPipeData)};
  Status s = set.Commit(data);
  other.join();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("created by someone else"), std::string::npos) << s.ToString();
  EXPECT_EQ(Slurp(P("out")), "the other writer's");
  EXPECT_EQ(Names(), (std::vector<std::string>{"fifo", "out"}));
  // The check before the work says the same earlier.
  Status early = WriteSet({P("out")}, {"mine"}, false);
  EXPECT_NE(early.message().find("already exists"), std::string::npos) << early.ToString();
}

// Item 8: one output of a set fails, so none is left, and a replaced file
// gets its old contents back (the failure comes after it was exchanged).
TEST_P(Outputs, ASetIsAllOrNothing) {
  { std::ofstream(P("old")) << "old contents"; }
  ASSERT_EQ(mkfifo(P("fifo").c_str(), 0600), 0);
  OutputSet set(true, GetParam());
  for (const char* name : {"old", "new", "late", "fifo"}) ASSERT_TRUE(set.Add(P(name)).ok());
  std::thread other = WhileCommitting(P("fifo"), [&] { fs::create_directory(P("late")); });
  const ByteView data[] = {AsBytes("A"), AsBytes("B"), AsBytes("C"), AsBytes(kPipeData)};
  Status s = set.Commit(data);
  other.join();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("late"), std::string::npos) << s.ToString();
  EXPECT_EQ(Slurp(P("old")), "old contents");
  EXPECT_FALSE(fs::exists(P("new")));
  EXPECT_EQ(Names(), (std::vector<std::string>{"fifo", "late", "old"}));

  // A set whose direct output fails leaves no file either.
  Status full = WriteSet({P("new"), "/dev/full"}, {"B", "C"}, false);
  ASSERT_FALSE(full.ok());
  EXPECT_NE(full.message().find("/dev/full"), std::string::npos) << full.ToString();
  EXPECT_FALSE(fs::exists(P("new")));
  EXPECT_EQ(Names(), (std::vector<std::string>{"fifo", "late", "old"}));
}

// Item 6: links are followed and kept; devices and FIFOs written, not replaced.
TEST_P(Outputs, NonRegularTargetsAreWrittenNotReplaced) {
  { std::ofstream(P("target")) << "old"; }
  fs::create_symlink("target", P("rel-link"));
  fs::create_symlink(P("chain-end"), P("dangling"));
  fs::create_symlink(P("rel-link"), P("link-to-link"));
  ASSERT_TRUE(WriteSet({P("link-to-link")}, {"via two links"}, true).ok());
  EXPECT_TRUE(fs::is_symlink(P("rel-link")));
  EXPECT_TRUE(fs::is_symlink(P("link-to-link")));
  EXPECT_EQ(Slurp(P("target")), "via two links");
  Status no_force = WriteSet({P("rel-link")}, {"x"}, false);
  EXPECT_FALSE(no_force.ok());
  EXPECT_NE(no_force.message().find("-> " + P("target")), std::string::npos) << no_force.ToString();
  ASSERT_TRUE(WriteSet({P("dangling")}, {"created"}, false).ok());
  EXPECT_TRUE(fs::is_symlink(P("dangling")));
  EXPECT_EQ(Slurp(P("chain-end")), "created");

  // /dev/null needs no -f and stays the device.
  ASSERT_TRUE(WriteSet({"/dev/null"}, {"nothing"}, false).ok());
  struct stat st;
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));

  // A hard-linked file is refused even with -f; both names keep their data.
  { std::ofstream(P("h1")) << "shared"; }
  fs::create_hard_link(P("h1"), P("h2"));
  Status hard = WriteSet({P("h1")}, {"x"}, true);
  ASSERT_FALSE(hard.ok());
  EXPECT_NE(hard.message().find("2 hard links"), std::string::npos) << hard.ToString();
  EXPECT_EQ(Slurp(P("h2")), "shared");

  Status dir = WriteSet({dir_.string()}, {"x"}, true);
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.message().find("is a directory"), std::string::npos) << dir.ToString();
  Status missing = WriteSet({P("no/such/dir/file")}, {"x"}, false);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("cannot create a file in"), std::string::npos)
      << missing.ToString();
  Status twice = WriteSet({P("same"), P("./same")}, {"x", "y"}, false);
  EXPECT_FALSE(twice.ok());
  EXPECT_FALSE(fs::exists(P("same")));
}

// Item 6 as root: a device node made here (a copy of /dev/null) must survive
// -f. Creating one needs CAP_MKNOD; without it the check cannot be made.
TEST_P(Outputs, ADeviceNodeSurvivesForce) {
  if (mknod(P("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod failed (" << std::strerror(errno) << "): needs CAP_MKNOD";
  const int fd = open(P("null").c_str(), O_WRONLY);
  if (fd < 0) GTEST_SKIP() << "the node cannot be opened (" << std::strerror(errno)
                           << "): " << dir_ << " is on a nodev file system";
  close(fd);
  ASSERT_TRUE(WriteSet({P("null")}, {"data"}, true).ok());
  struct stat st;
  ASSERT_EQ(lstat(P("null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
}

// Item 8: SIGINT, SIGTERM and SIGHUP while a file is staged remove the named
// temporary (an unnamed one needs nothing) and still end the process by the
// signal. The child stages, then blocks opening a FIFO nobody reads.
TEST_P(Outputs, SignalsLeaveNoTemporaryBehind) {
  ASSERT_EQ(mkfifo(P("fifo").c_str(), 0600), 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(strsignal(sig));
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      InstallOutputCleanup();
      OutputSet set(false, GetParam());
      if (!set.Add(P("out")).ok() || !set.Add(P("fifo")).ok()) _exit(3);
      const ByteView data[] = {AsBytes("x"), AsBytes("y")};
      (void)set.Commit(data);
      _exit(4);
    }
    // Wait until the child holds its staged file open (named or unnamed, it
    // shows in /proc as a descriptor into this directory).
    bool staged = false;
    for (int i = 0; i < 1000 && !staged; ++i) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(child) + "/fd", ec)) {
        const fs::path target = fs::read_symlink(e.path(), ec);
        if (!ec && target.string().rfind((dir_ / "").string(), 0) == 0 &&
            target.filename() != "fifo")
          staged = true;
      }
      if (!staged) usleep(5000);
    }
    ASSERT_TRUE(staged) << "the child never staged its output";
    if (GetParam() == Staging::kNamed) {
      EXPECT_EQ(Names().size(), 2u) << "no named temporary staged";
    }
    kill(child, sig);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(Names(), std::vector<std::string>{"fifo"});
  }
}

INSTANTIATE_TEST_SUITE_P(BothStagings, Outputs,
                         ::testing::Values(Staging::kUnnamedWherePossible, Staging::kNamed),
                         [](const auto& info) {
                           return info.param == Staging::kNamed ? std::string("Named")
                                                                : std::string("Unnamed");
                         });

}  // namespace
}  // namespace csrbf::tools
