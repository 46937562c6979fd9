// ReadPlyFile and ReadPlyStream on what is not a plain file (issue 14, items
// 4 and 12): directories, FIFOs, endless streams. Every input must give a
// result or a clear error having read no more than the header allows.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>

#include "csrbf/ply.h"

namespace csrbf {
namespace {

namespace fs = std::filesystem;

// An endless input: `head` once, then `pattern` forever. Counts what was read.
class EndlessBuf : public std::streambuf {
 public:
  EndlessBuf(std::string head, std::string pattern) : head_(std::move(head)), pattern_(std::move(pattern)) {}
  uint64_t served() const { return served_; }

 protected:
  int_type underflow() override {
    buf_.clear();
    if (!head_.empty()) buf_.swap(head_);
    while (buf_.size() < 4096) buf_ += pattern_;
    served_ += buf_.size();
    setg(buf_.data(), buf_.data(), buf_.data() + buf_.size());
    return traits_type::to_int_type(buf_[0]);
  }

 private:
  std::string head_, pattern_, buf_;
  uint64_t served_ = 0;
};

const std::string kHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nend_header\n";
const std::string kBody = "0 0 0\n1 0 0\n0 1 0\n";

class PlyStream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("csrbf_ply_stream_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PlyStream, ADirectoryIsAnIoErrorNotACrash) {
  auto r = ReadPlyFile(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kIoError);
  EXPECT_NE(r.status().message().find("is a directory"), std::string::npos) << r.status().ToString();
  auto missing = ReadPlyFile((dir_ / "missing.ply").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("No such file"), std::string::npos)
      << missing.status().ToString();
}

TEST_F(PlyStream, AFifoIsReadLikeAFile) {
  const std::string fifo = (dir_ / "in.ply").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] {
    std::ofstream(fifo, std::ios::binary) << kHeader << kBody;
  });
  auto r = ReadPlyFile(fifo, PlyReadOptions{.compute_normals = false});
  writer.join();
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->positions, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
}

TEST_F(PlyStream, StreamsGiveWhatFilesGive) {
  std::istringstream in(kHeader + kBody);
  auto r = ReadPlyStream(in, "standard input", PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->positions.size(), 3u);
  std::istringstream bad(kHeader + "0 0 0\n1 0\n");
  auto e = ReadPlyStream(bad, "standard input");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("standard input"), std::string::npos) << e.status().ToString();
}

// Reads `head` and then `pattern` forever; expects `code` having been served
// at most `most` bytes.
void ExpectStops(const std::string& head, const std::string& pattern, ErrorCode code,
                 uint64_t most, const char* needle = "", PlyReadOptions options = {}) {
  SCOPED_TRACE(head.substr(0, 20) + " + endless " + pattern.substr(0, 12));
  EndlessBuf buf(head, pattern);
  std::istream in(&buf);
  auto r = ReadPlyStream(in, "stream", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), code) << r.status().ToString();
  EXPECT_NE(r.status().message().find(needle), std::string::npos) << r.status().ToString();
  EXPECT_LE(buf.served(), most) << "read on past where it could stop";
}

constexpr uint64_t kPiece = 1 << 17;  // what one read may have fetched beyond the stop

// `yes`, /dev/zero, noise: refused from the first bytes.
TEST_F(PlyStream, EndlessNonPlyStopsAtTheFirstBytes) {
  for (const std::string& pattern : {std::string("y\n"), std::string(1, '\0'), std::string("\x89PNG")})
    ExpectStops("", pattern, ErrorCode::kBadMagic, kPiece, "not a PLY");
  // "ply" and blanks that never end the line: refused at the header limit.
  ExpectStops("ply", " ", ErrorCode::kLimitExceeded, (1 << 20) + kPiece);
}

// An endless header is refused at max_header_bytes.
TEST_F(PlyStream, EndlessHeaderStopsAtTheHeaderLimit) {
  ExpectStops("ply\nformat ascii 1.0\n", "comment more\n", ErrorCode::kLimitExceeded,
              (1 << 20) + kPiece, "end_header");
}

// A valid header, then more lines than it declares, forever: reading stops
// at the first line past the last vertex, which the error names.
TEST_F(PlyStream, EndlessAsciiBodyStopsAfterTheDeclaredLines) {
  ExpectStops(kHeader, "0.5 0.5 0.5\n", ErrorCode::kCorrupt, kPiece,
              "line 11: \"0.5\" after the last element");
}

// Endless blank lines carry no structure to stop at: the byte limit does.
TEST_F(PlyStream, EndlessBlanksStopAtTheInputLimit) {
  PlyReadOptions opt;
  opt.max_input_bytes = 1 << 20;
  ExpectStops(kHeader + kBody, "\n", ErrorCode::kLimitExceeded, (1 << 20) + kPiece,
              "max_input_bytes", opt);
}

// A binary body ends where its header says: padding after it, even endless,
// is neither read nor an error.
TEST_F(PlyStream, BinaryBodyIsNotReadPastItsEnd) {
  std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  std::string body;
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}) {
    char b[4];
    std::memcpy(b, &v, 4);
    body.append(b, 4);
  }
  EndlessBuf buf(head + body, std::string(1, '\0'));
  std::istream in(&buf);
  auto r = ReadPlyStream(in, "stream", PlyReadOptions{.compute_normals = false});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->positions, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_LE(buf.served(), kPiece);
}

}  // namespace
}  // namespace csrbf
