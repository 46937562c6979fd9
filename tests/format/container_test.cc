#include "csrbf/container.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "csrbf/crc32c.h"

namespace csrbf {
namespace {

Header SampleHeader() {
  Header h;
  h.point_count = 5;
  h.center_count = 10;
  h.kernel = Kernel::kC2;
  h.position_bits = 12;
  h.normal_bits = 8;
  h.sigma = 0.25;
  h.delta = 0.01;
  h.bbox_min = {-1, -2, -3};
  h.bbox_extent = {2, 4, 6};
  return h;
}

Bytes Payload(size_t n, uint8_t seed) {
  Bytes b(n);
  for (size_t i = 0; i < n; ++i) b[i] = uint8_t(seed + 31 * i);
  return b;
}

// A complete file: HEAD, an optional chunk, POSN, NORM, COEF, DONE.
Bytes SampleFile(const Header& h = SampleHeader()) {
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  EXPECT_TRUE(w.WriteHeader(h).ok());
  EXPECT_TRUE(w.WriteChunk(kTagMeta, AsBytes("encoder=test")).ok());
  EXPECT_TRUE(w.WriteChunk(kTagPositions, Payload(7, 1)).ok());
  EXPECT_TRUE(w.WriteChunk(kTagNormals, Payload(3, 2)).ok());
  if (h.offsurface_rule == OffSurfaceRule::kHalvings) {
    EXPECT_TRUE(w.WriteChunk(kTagHalvings, Payload(1, 4)).ok());
  }
  EXPECT_TRUE(w.WriteChunk(kTagCoefficients, Payload(20, 3)).ok());
  EXPECT_TRUE(w.Finish().ok());
  EXPECT_EQ(w.bytes_written(), out.size());
  return out;
}

// The canonical result of reading a file: the events and payloads in order,
// or the error. Two reads agree iff these strings are equal.
std::string Drain(ContainerReader& r, bool close_when_starved) {
  std::string log;
  for (;;) {
    auto e = r.Next();
    if (!e.ok()) return log + "ERROR " + e.status().ToString();
    switch (*e) {
      case ContainerEvent::kNeedMoreInput:
        if (!close_when_starved) return log;
        r.Close();
        continue;
      case ContainerEvent::kHeader:
        log += "header N=" + std::to_string(r.header().point_count) + "\n";
        break;
      case ContainerEvent::kChunk:
      case ContainerEvent::kOptionalChunk:
        log += (*e == ContainerEvent::kChunk ? "chunk " : "optional ") + TagName(r.chunk().tag) +
               " @" + std::to_string(r.chunk().offset) + " [" +
               std::string(r.chunk().payload.begin(), r.chunk().payload.end()) + "]\n";
        break;
      case ContainerEvent::kDone:
        return log + "done";
    }
  }
}

std::string ReadWhole(ByteView file) {
  ContainerReader r;
  r.Push(file);
  r.Close();
  return Drain(r, true);
}

std::string ReadInPieces(ByteView file, const std::vector<size_t>& cuts) {
  ContainerReader r;
  std::string log;
  size_t prev = 0;
  for (size_t c : cuts) {
    r.Push(file.subspan(prev, c - prev));
    log += Drain(r, false);
    prev = c;
  }
  r.Push(file.subspan(prev));
  r.Close();
  return log + Drain(r, true);
}

uint32_t Seed() {
  const char* s = std::getenv("CSRBF_SEED");
  uint32_t seed = s ? uint32_t(std::strtoul(s, nullptr, 10)) : 20261214u;
  std::printf("CSRBF_SEED=%u\n", seed);
  return seed;
}

TEST(Header, RoundTripsThroughSerializeAndParse) {
  Header h = SampleHeader();
  h.kernel = Kernel::kC6;
  h.coefficient_mode = CoefficientMode::kLossyUniform;
  h.coefficient_bits = 12;
  h.offsurface_rule = OffSurfaceRule::kHalvings;
  Bytes b = SerializeHeader(h);
  ASSERT_EQ(b.size(), kHeaderPayloadSizeV1);
  auto back = ParseHeader(b, 0, Limits());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, h);
}

TEST(Header, RejectsEveryOutOfRangeField) {
  struct Case {
    const char* name;
    void (*mutate)(Header&);
    ErrorCode code;
  };
  const Case cases[] = {
      {"zero points", [](Header& h) { h.point_count = 0; h.center_count = 0; }, ErrorCode::kCorrupt},
      {"2^31 points", [](Header& h) { h.point_count = 1u << 31; h.center_count = 0; }, ErrorCode::kLimitExceeded},
      {"M != 2N", [](Header& h) { h.center_count = 9; }, ErrorCode::kCorrupt},
      {"kernel 4", [](Header& h) { h.kernel = Kernel(4); }, ErrorCode::kUnsupportedFeature},
      {"position_bits 0", [](Header& h) { h.position_bits = 0; }, ErrorCode::kCorrupt},
      {"position_bits 25", [](Header& h) { h.position_bits = 25; }, ErrorCode::kCorrupt},
      {"more points than cells", [](Header& h) { h.position_bits = 1; h.point_count = 9; h.center_count = 18; }, ErrorCode::kCorrupt},
      {"normal_bits 1", [](Header& h) { h.normal_bits = 1; }, ErrorCode::kCorrupt},
      {"normal_bits 17", [](Header& h) { h.normal_bits = 17; }, ErrorCode::kCorrupt},
      {"lossless with bits", [](Header& h) { h.coefficient_bits = 12; }, ErrorCode::kCorrupt},
      {"ppm order 9", [](Header& h) { h.ppm_order = 9; }, ErrorCode::kCorrupt},
      {"lossy with 1 bit", [](Header& h) { h.coefficient_mode = CoefficientMode::kLossyUniform; h.coefficient_bits = 1; }, ErrorCode::kCorrupt},
      {"mode 7", [](Header& h) { h.coefficient_mode = CoefficientMode(7); }, ErrorCode::kUnsupportedFeature},
      {"rule 2", [](Header& h) { h.offsurface_rule = OffSurfaceRule(2); }, ErrorCode::kUnsupportedFeature},
      {"sigma 0", [](Header& h) { h.sigma = 0; }, ErrorCode::kCorrupt},
      {"sigma NaN", [](Header& h) { h.sigma = std::nan(""); }, ErrorCode::kCorrupt},
      {"sigma Inf", [](Header& h) { h.sigma = INFINITY; }, ErrorCode::kCorrupt},
      {"delta >= sigma", [](Header& h) { h.delta = h.sigma; }, ErrorCode::kCorrupt},
      {"delta negative", [](Header& h) { h.delta = -0.01; }, ErrorCode::kCorrupt},
      {"bbox NaN", [](Header& h) { h.bbox_min.y = std::nan(""); }, ErrorCode::kCorrupt},
      {"extent negative", [](Header& h) { h.bbox_extent.z = -1; }, ErrorCode::kCorrupt},
      {"extent overflow", [](Header& h) { h.bbox_min.x = 1.7e308; h.bbox_extent.x = 1.7e308; }, ErrorCode::kCorrupt},
      // spec §4.3 magnitudes (issue 14: each of these hung the evaluator).
      {"sigma 1.7e308", [](Header& h) { h.sigma = 1.7e308; h.delta = 1e308; }, ErrorCode::kCorrupt},
      {"sigma above 2^64", [](Header& h) { h.sigma = 0x1.0000000000001p64; }, ErrorCode::kCorrupt},
      {"huge box", [](Header& h) { h.bbox_min = {-1.7e308, -1.7e308, -1.7e308}; h.bbox_extent = {1.7e308, 1.7e308, 1.7e308}; h.sigma = 1.7e308; h.delta = 1.6e308; }, ErrorCode::kCorrupt},
      {"bbox_min below -2^64", [](Header& h) { h.bbox_min.y = -0x1.0000000000001p64; }, ErrorCode::kCorrupt},
      {"box end above 2^64", [](Header& h) { h.bbox_min.z = 0x1p63; h.bbox_extent.z = 0x1.0000000000002p63; }, ErrorCode::kCorrupt},
      {"required feature", [](Header& h) { h.required_features = 1; }, ErrorCode::kUnsupportedFeature},
  };
  for (const Case& c : cases) {
    Header h = SampleHeader();
    c.mutate(h);
    auto r = ParseHeader(SerializeHeader(h), 0, Limits(), 100);
    ASSERT_FALSE(r.ok()) << c.name;
    EXPECT_EQ(r.status().code(), c.code) << c.name << ": " << r.status().ToString();
    EXPECT_TRUE(r.status().has_offset()) << c.name;
    EXPECT_GE(r.status().offset(), 100u) << c.name;
  }
}

// spec §4.3: the magnitude bound is inclusive, and a zero extent (every
// point in one place) stays valid.
TEST(Header, MagnitudesUpTo2To64AreValid) {
  Header h = SampleHeader();
  h.bbox_min = {-0x1p64, 0x1p64, -0x1p63};
  h.bbox_extent = {0x1p65, 0, 0x1p64 + 0x1p63};
  h.sigma = 0x1p64;
  h.delta = 0x1p63;
  auto r = ParseHeader(SerializeHeader(h), 0, Limits());
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  h.sigma = 1e-300;  // no lower bound: a tiny support costs nothing
  h.delta = 1e-301;
  EXPECT_TRUE(ParseHeader(SerializeHeader(h), 0, Limits()).ok());
}

TEST(Header, OptionalFeatureBitsAreIgnored) {
  Header h = SampleHeader();
  h.optional_features = 0xFFFFFFFF;
  EXPECT_TRUE(ParseHeader(SerializeHeader(h), 0, Limits()).ok());
}

TEST(Header, CallerLimitIsEnforced) {
  Limits tight;
  tight.max_points = 4;
  auto r = ParseHeader(SerializeHeader(SampleHeader()), 0, tight);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kLimitExceeded);
}

TEST(Header, LongerPayloadOnlyFromALaterMinorVersion) {
  Bytes b = SerializeHeader(SampleHeader());
  b.push_back(0);
  EXPECT_FALSE(ParseHeader(b, 0, Limits()).ok());
  EXPECT_TRUE(ParseHeader(b, 1, Limits()).ok());
  b.resize(95);
  EXPECT_FALSE(ParseHeader(b, 1, Limits()).ok());
}

TEST(Container, RoundTripsChunksInOrder) {
  Bytes file = SampleFile();
  auto str = [](const Bytes& b) { return std::string(b.begin(), b.end()); };
  EXPECT_EQ(ReadWhole(file),
            "header N=5\n"
            "optional meta @120 [encoder=test]\n"
            "chunk POSN @144 [" + str(Payload(7, 1)) + "]\n"
            "chunk NORM @163 [" + str(Payload(3, 2)) + "]\n"
            "chunk COEF @178 [" + str(Payload(20, 3)) + "]\n"
            "done");
}

TEST(Container, WriterPadsShortStreamsToTheMinimum) {
  Header h = SampleHeader();
  h.point_count = 100;  // minimum stream payload ceil(100/8) = 13
  h.center_count = 200;
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  ASSERT_TRUE(w.WriteHeader(h).ok());
  ASSERT_TRUE(w.WriteChunk(kTagPositions, Payload(2, 9)).ok());
  ContainerReader r;
  r.Push(out);
  ASSERT_EQ(*r.Next(), ContainerEvent::kHeader);
  ASSERT_EQ(*r.Next(), ContainerEvent::kChunk);
  ASSERT_EQ(r.chunk().payload.size(), 13u);
  EXPECT_EQ(r.chunk().payload[0], Payload(2, 9)[0]);
  for (size_t i = 2; i < 13; ++i) EXPECT_EQ(r.chunk().payload[i], 0);
}

TEST(Container, WriterRefusesOutOfOrderChunks) {
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  EXPECT_FALSE(w.WriteChunk(kTagPositions, {}).ok());  // before HEAD
  ASSERT_TRUE(w.WriteHeader(SampleHeader()).ok());
  EXPECT_FALSE(w.WriteChunk(kTagNormals, Payload(1, 0)).ok());
  EXPECT_FALSE(w.Finish().ok());  // streams missing
}

TEST(Container, SameResultForEverySplit) {
  Bytes file = SampleFile();
  const std::string whole = ReadWhole(file);
  ASSERT_NE(whole.find("done"), std::string::npos);
  std::vector<size_t> every;
  for (size_t i = 1; i < file.size(); ++i) every.push_back(i);
  EXPECT_EQ(ReadInPieces(file, every), whole);
  std::mt19937 rng(Seed());
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<size_t> cuts;
    for (size_t i = 1; i < file.size(); ++i)
      if (rng() % 7 == 0) cuts.push_back(i);
    EXPECT_EQ(ReadInPieces(file, cuts), whole);
  }
}

TEST(Container, EveryTruncationIsACleanError) {
  Bytes file = SampleFile();
  for (size_t n = 0; n < file.size(); ++n) {
    std::string got = ReadWhole(ByteView(file.data(), n));
    EXPECT_NE(got.find("ERROR truncated"), std::string::npos) << "length " << n << ": " << got;
  }
}

TEST(Container, EveryBitFlipIsCaught) {
  Bytes file = SampleFile();
  const std::string whole = ReadWhole(file);
  for (size_t byte = 0; byte < file.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = file;
      bad[byte] ^= uint8_t(1 << bit);
      std::string got = ReadWhole(bad);
      // Every chunk byte is under a CRC (flipping a tag's case bit, which makes
      // a mandatory chunk optional, included). The preamble has no CRC by
      // design: a flipped magic or major version fails, while a flipped
      // format_minor still reads the same file (spec §2.2).
      const bool minor_version_byte = byte == 10 || byte == 11;
      if (minor_version_byte) {
        EXPECT_EQ(got, whole) << "byte " << byte << " bit " << bit;
      } else {
        EXPECT_NE(got.find("ERROR"), std::string::npos)
            << "byte " << byte << " bit " << bit << " decoded as:\n" << got;
      }
    }
  }
}

TEST(Container, UnknownOptionalChunkIsSkipped) {
  Bytes file = SampleFile();
  // Insert an unknown optional chunk "zzzz" right after HEAD (offset 120).
  Bytes extra;
  ContainerWriter w(AppendTo(&extra));
  ASSERT_TRUE(w.WriteHeader(SampleHeader()).ok());
  const size_t head_end = extra.size();
  ASSERT_TRUE(w.WriteChunk(MakeTag("zzzz"), AsBytes("future stuff")).ok());
  Bytes chunk(extra.begin() + head_end, extra.end());
  file.insert(file.begin() + head_end, chunk.begin(), chunk.end());
  std::string got = ReadWhole(file);
  EXPECT_NE(got.find("optional zzzz"), std::string::npos) << got;
  EXPECT_NE(got.find("done"), std::string::npos) << got;
}

TEST(Container, UnknownMandatoryChunkIsRejected) {
  Bytes file = SampleFile();
  Bytes extra;
  ContainerWriter w(AppendTo(&extra));
  ASSERT_TRUE(w.WriteHeader(SampleHeader()).ok());
  const size_t head_end = extra.size();
  // Build a valid-CRC chunk with a mandatory unknown tag by hand.
  Bytes chunk = {'X', 'T', 'R', 'A', 0, 0, 0, 0};
  uint32_t crc = Crc32c(chunk);
  chunk.resize(12);
  StoreLE32(chunk.data() + 8, crc);
  file.insert(file.begin() + head_end, chunk.begin(), chunk.end());
  std::string got = ReadWhole(file);
  EXPECT_NE(got.find("ERROR unsupported feature: unknown mandatory chunk XTRA"), std::string::npos)
      << got;
}

TEST(Container, WrongVersionIsRejectedClearly) {
  Bytes file = SampleFile();
  file[8] = 2;  // format_major 2
  EXPECT_NE(ReadWhole(file).find(
                "ERROR unsupported version: format version 2.0 is not supported (this decoder "
                "reads format 1.x) (at byte 8)"),
            std::string::npos)
      << ReadWhole(file);
}

TEST(Container, LaterMinorVersionIsRead) {
  Bytes file = SampleFile();
  file[10] = 3;  // format 1.3: readable, fields appended to HEAD would be ignored
  EXPECT_NE(ReadWhole(file).find("done"), std::string::npos);
}

TEST(Container, BadMagicFailsOnTheFirstByte) {
  ContainerReader r;
  const uint8_t gif[] = {'G'};
  r.Push(gif);
  auto e = r.Next();
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), ErrorCode::kBadMagic);
}

TEST(Container, TrailingDataIsRejected) {
  Bytes file = SampleFile();
  file.push_back(0);
  EXPECT_NE(ReadWhole(file).find("ERROR corrupt: trailing data after the DONE chunk"),
            std::string::npos);
}

TEST(Container, HugeDeclaredLengthFailsBeforeBuffering) {
  Bytes file = SampleFile();
  // POSN chunk at offset 144: declare 2^31 bytes.
  StoreLE32(file.data() + 144 + 4, 0x80000000u);
  ContainerReader r;
  r.Push(ByteView(file.data(), 144 + 8));
  std::string got = Drain(r, false);
  EXPECT_NE(got.find("ERROR limit exceeded"), std::string::npos) << got;
}

TEST(Container, StreamBelowMinimumPayloadIsRejected) {
  Header h = SampleHeader();
  h.point_count = 100;
  h.center_count = 200;
  Bytes file;
  ContainerWriter w(AppendTo(&file));
  ASSERT_TRUE(w.WriteHeader(h).ok());
  Bytes chunk = {'P', 'O', 'S', 'N', 1, 0, 0, 0, 42};
  uint32_t crc = Crc32c(chunk);
  chunk.resize(13);
  StoreLE32(chunk.data() + 9, crc);
  file.insert(file.end(), chunk.begin(), chunk.end());
  EXPECT_NE(ReadWhole(file).find("below the minimum ceil(N/8) = 13"), std::string::npos);
}

TEST(Container, OffsChunkRequiredOnlyWithHalvings) {
  Header h = SampleHeader();
  h.offsurface_rule = OffSurfaceRule::kHalvings;
  EXPECT_NE(ReadWhole(SampleFile(h)).find("chunk OFFS"), std::string::npos);
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  ASSERT_TRUE(w.WriteHeader(h).ok());
  ASSERT_TRUE(w.WriteChunk(kTagPositions, Payload(1, 0)).ok());
  ASSERT_TRUE(w.WriteChunk(kTagNormals, Payload(1, 0)).ok());
  EXPECT_FALSE(w.WriteChunk(kTagCoefficients, Payload(1, 0)).ok());
}

TEST(ListChunks, ReportsSizesAndChecksums) {
  Bytes file = SampleFile();
  ContainerSummary s = ListChunks(file);
  EXPECT_TRUE(s.problem.ok()) << s.problem.ToString();
  ASSERT_EQ(s.chunks.size(), 6u);
  EXPECT_EQ(TagName(s.chunks[0].tag), "HEAD");
  EXPECT_EQ(s.chunks[0].payload_bytes, 96u);
  EXPECT_EQ(TagName(s.chunks[5].tag), "DONE");
  file[153] ^= 1;  // inside POSN payload (152..158)
  s = ListChunks(file);
  EXPECT_EQ(s.problem.code(), ErrorCode::kChecksumMismatch);
  EXPECT_FALSE(s.chunks[2].crc_ok);
  EXPECT_TRUE(s.chunks[3].crc_ok);
  for (size_t n = 0; n < file.size(); ++n) (void)ListChunks(ByteView(file.data(), n));
}

}  // namespace
}  // namespace csrbf
