#include "csrbf/status.h"

#include <gtest/gtest.h>

#include "csrbf/bytes.h"
#include "csrbf/crc32c.h"

namespace csrbf {
namespace {

TEST(Crc32c, MatchesTheCastagnoliCheckValue) {
  EXPECT_EQ(Crc32c(AsBytes("123456789")), 0xE3069283u);
  EXPECT_EQ(Crc32c(AsBytes("")), 0u);
}

TEST(Crc32c, ChainsOverPieces) {
  std::string s = "the quick brown fox jumps over the lazy dog, twice over";
  for (size_t cut = 0; cut <= s.size(); ++cut) {
    uint32_t a = Crc32c(AsBytes(std::string_view(s).substr(0, cut)));
    EXPECT_EQ(Crc32c(AsBytes(std::string_view(s).substr(cut)), a), Crc32c(AsBytes(s)));
  }
}

TEST(Status, ToStringNamesCodeMessageAndOffset) {
  Status s(ErrorCode::kCorrupt, "HEAD: sigma is NaN", 40);
  EXPECT_EQ(s.ToString(), "corrupt: HEAD: sigma is NaN (at byte 40)");
  EXPECT_EQ(s.WithContext("file.csrbf").message(), "file.csrbf: HEAD: sigma is NaN");
  EXPECT_TRUE(Status().ok());
}

TEST(ByteReader, ReportsTruncationWithAbsoluteOffset) {
  const uint8_t data[] = {1, 2, 3};
  ByteReader r(ByteView(data, 3), 100, "HEAD payload");
  auto a = r.ReadU16();
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*a, 0x0201);
  auto b = r.ReadU32();
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), ErrorCode::kTruncated);
  EXPECT_EQ(b.status().offset(), 102u);
}

TEST(ByteWriter, RoundTripsEveryWidth) {
  Bytes buf;
  ByteWriter w(&buf);
  w.WriteU8(0xAB);
  w.WriteU16(0xBEEF);
  w.WriteU32(0xDEADBEEF);
  w.WriteU64(0x0123456789ABCDEFull);
  w.WriteF32(-1.5f);
  w.WriteF64(3.25);
  ByteReader r(buf);
  EXPECT_EQ(*r.ReadU8(), 0xAB);
  EXPECT_EQ(*r.ReadU16(), 0xBEEF);
  EXPECT_EQ(*r.ReadU32(), 0xDEADBEEFu);
  EXPECT_EQ(*r.ReadU64(), 0x0123456789ABCDEFull);
  EXPECT_EQ(*r.ReadF32(), -1.5f);
  EXPECT_EQ(*r.ReadF64(), 3.25);
  EXPECT_TRUE(r.empty());
}

}  // namespace
}  // namespace csrbf
