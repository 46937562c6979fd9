#include "wasm/zstd/zstd_frame.h"

namespace csrbf::zstd_frame {
namespace {

constexpr uint32_t kFrameMagic = 0xFD2FB528u;
constexpr uint32_t kSkippableMagicMask = 0xFFFFFFF0u;
constexpr uint32_t kSkippableMagic = 0x184D2A50u;
// libzstd refuses window descriptors beyond 2^31 when it parses the header
// (ZSTD_WINDOWLOG_MAX on 64-bit hosts).
constexpr int kMaxWindowLog = 31;

uint64_t LoadLE(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

Error ParseFrameHeader(const uint8_t* src, size_t size, FrameHeader* header) {
  *header = FrameHeader();
  if (size < 4) return Error::kSrcSizeWrong;
  const uint32_t magic = uint32_t(LoadLE(src, 4));
  if ((magic & kSkippableMagicMask) == kSkippableMagic) {  // §3.1.2
    if (size < 8) return Error::kSrcSizeWrong;
    header->skippable = true;
    header->has_content_size = true;
    header->header_bytes = 8;
    header->skippable_bytes = uint32_t(LoadLE(src + 4, 4));
    return Error::kNone;
  }
  if (magic != kFrameMagic) return Error::kPrefixUnknown;
  if (size < 5) return Error::kSrcSizeWrong;
  // Frame_Header_Descriptor: FCS flag (2 bits), Single_Segment, unused,
  // reserved (must be 0), Content_Checksum, Dictionary_ID flag (2 bits).
  const uint8_t fhd = src[4];
  const int fcs_flag = fhd >> 6;
  const bool single_segment = (fhd >> 5) & 1;
  if (fhd & 0x08) return Error::kFrameParameterUnsupported;
  header->checksum = (fhd >> 2) & 1;
  static constexpr int kDictionaryIdBytes[4] = {0, 1, 2, 4};
  const int did_bytes = kDictionaryIdBytes[fhd & 3];
  const int fcs_bytes = fcs_flag == 0 ? (single_segment ? 1 : 0) : (1 << fcs_flag);
  const size_t bytes = 5 + (single_segment ? 0 : 1) + did_bytes + fcs_bytes;
  if (size < bytes) return Error::kSrcSizeWrong;
  size_t at = 5;
  if (!single_segment) {
    const uint8_t wd = src[at++];
    const int window_log = 10 + (wd >> 3);
    if (window_log > kMaxWindowLog) return Error::kWindowTooLarge;
    const uint64_t base = uint64_t{1} << window_log;
    header->window_size = base + (base / 8) * (wd & 7);
  }
  header->dictionary_id = uint32_t(LoadLE(src + at, did_bytes));
  at += did_bytes;
  if (fcs_bytes > 0) {
    header->has_content_size = true;
    header->content_size = LoadLE(src + at, fcs_bytes) + (fcs_bytes == 2 ? 256 : 0);
    if (single_segment) header->window_size = header->content_size;
  }
  header->header_bytes = bytes;
  return Error::kNone;
}

Error FindFrameBytes(const uint8_t* src, size_t size, const FrameHeader& header,
                     size_t* frame_bytes) {
  if (header.skippable) {
    if (size - header.header_bytes < header.skippable_bytes) return Error::kSrcSizeWrong;
    *frame_bytes = header.header_bytes + header.skippable_bytes;
    return Error::kNone;
  }
  size_t at = header.header_bytes;
  for (bool last = false; !last;) {
    if (size - at < 3) return Error::kSrcSizeWrong;
    const uint32_t block = uint32_t(LoadLE(src + at, 3));
    at += 3;
    last = block & 1;
    const int type = (block >> 1) & 3;
    const uint32_t block_size = block >> 3;
    if (type == 3) return Error::kCorrupt;      // reserved block type
    const size_t body = type == 1 ? 1 : block_size;  // an RLE block stores one byte
    if (size - at < body) return Error::kSrcSizeWrong;
    at += body;
  }
  if (header.checksum) {
    if (size - at < 4) return Error::kSrcSizeWrong;
    at += 4;
  }
  *frame_bytes = at;
  return Error::kNone;
}

namespace {

constexpr uint64_t kPrime1 = 0x9E3779B185EBCA87ull;
constexpr uint64_t kPrime2 = 0xC2B2AE3D27D4EB4Full;
constexpr uint64_t kPrime3 = 0x165667B19E3779F9ull;
constexpr uint64_t kPrime4 = 0x85EBCA77C2B2AE63ull;
constexpr uint64_t kPrime5 = 0x27D4EB2F165667C5ull;

uint64_t Rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
uint64_t Round(uint64_t acc, uint64_t lane) { return Rotl(acc + lane * kPrime2, 31) * kPrime1; }
uint64_t Merge(uint64_t acc, uint64_t v) { return (acc ^ Round(0, v)) * kPrime1 + kPrime4; }

}  // namespace

// The XXH64 algorithm as its specification (xxHash doc/xxhash_spec.md) states
// it: four lanes over 32-byte stripes, then the tail in 8, 4 and 1-byte steps,
// then the avalanche.
uint64_t Xxh64(const uint8_t* data, size_t size, uint64_t seed) {
  const uint8_t* p = data;
  const uint8_t* end = data + size;
  uint64_t h;
  if (size >= 32) {
    uint64_t v[4] = {seed + kPrime1 + kPrime2, seed + kPrime2, seed, seed - kPrime1};
    for (; end - p >= 32; p += 32)
      for (int i = 0; i < 4; ++i) v[i] = Round(v[i], LoadLE(p + 8 * i, 8));
    h = Rotl(v[0], 1) + Rotl(v[1], 7) + Rotl(v[2], 12) + Rotl(v[3], 18);
    for (int i = 0; i < 4; ++i) h = Merge(h, v[i]);
  } else {
    h = seed + kPrime5;
  }
  h += size;
  for (; end - p >= 8; p += 8) h = Rotl(h ^ Round(0, LoadLE(p, 8)), 27) * kPrime1 + kPrime4;
  if (end - p >= 4) {
    h = Rotl(h ^ (LoadLE(p, 4) * kPrime1), 23) * kPrime2 + kPrime3;
    p += 4;
  }
  for (; p < end; ++p) h = Rotl(h ^ (*p * kPrime5), 11) * kPrime1;
  h ^= h >> 33;
  h *= kPrime2;
  h ^= h >> 29;
  h *= kPrime3;
  h ^= h >> 32;
  return h;
}

}  // namespace csrbf::zstd_frame
