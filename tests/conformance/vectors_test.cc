// Decodes every conformance vector in spec/vectors (spec §12) with the
// decoder-only modules and compares with the expected content. The vectors
// are written by csrbf-make-vectors, never by this test.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "csrbf/decoder.h"
#include "csrbf/dump.h"

namespace csrbf {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::vector<fs::path> Vectors(const char* group) {
  std::vector<fs::path> out;
  fs::path dir = fs::path(CSRBF_SOURCE_DIR) / "spec" / "vectors" / group;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csrbf") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Conformance, ThereAreVectors) {
  EXPECT_GE(Vectors("valid").size(), 5u);
  EXPECT_GE(Vectors("invalid").size(), 5u);
}

TEST(Conformance, EveryValidVectorDecodesToItsDump) {
  for (const fs::path& p : Vectors("valid")) {
    SCOPED_TRACE(p.filename().string());
    std::string bytes = Slurp(p);
    auto dec = DecodeFile(AsBytes(bytes));
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    fs::path dump = p;
    dump.replace_extension(".dump");
    ASSERT_TRUE(fs::exists(dump));
    EXPECT_TRUE(CanonicalDump(*dec) == Slurp(dump)) << "decoded values differ from " << dump;

    // The same, fed one byte at a time.
    StreamDecoder s;
    for (char c : bytes) ASSERT_TRUE(s.Push(AsBytes(std::string_view(&c, 1))).ok());
    ASSERT_TRUE(s.Finish().ok());
    EXPECT_TRUE(CanonicalDump(s.result()) == Slurp(dump));

    // f at the probe points, within the tolerance of spec §5.5.
    auto f = dec->MakeImplicit();
    ASSERT_TRUE(f.ok());
    fs::path txt = p;
    txt.replace_extension(".txt");
    std::istringstream lines(Slurp(txt));
    std::string line;
    int probes = 0;
    while (std::getline(lines, line)) {
      if (line.rfind("probe ", 0) != 0) continue;
      std::istringstream ls(line.substr(6));
      Vec3 x;
      double expected;
      ls >> x.x >> x.y >> x.z >> expected;
      EXPECT_NEAR(f->Value(x), expected, 1e-9 * (1 + std::abs(expected))) << line;
      ++probes;
    }
    EXPECT_GT(probes, 0);
  }
}

TEST(Conformance, EveryInvalidVectorFailsWithItsError) {
  for (const fs::path& p : Vectors("invalid")) {
    SCOPED_TRACE(p.filename().string());
    fs::path txt = p;
    txt.replace_extension(".txt");
    std::string t = Slurp(txt);
    size_t at = t.find("expect ");
    ASSERT_NE(at, std::string::npos);
    std::string expected = t.substr(at + 7, t.find('\n', at) - at - 7);
    auto dec = DecodeFile(AsBytes(Slurp(p)));
    ASSERT_FALSE(dec.ok());
    EXPECT_EQ(std::string(ErrorCodeName(dec.status().code())), expected) << dec.status().ToString();
  }
}

}  // namespace
}  // namespace csrbf
