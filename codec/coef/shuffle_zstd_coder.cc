// spec §10.6: the fast lossless mode, byte-plane shuffle then zstd (decoding
// half; the encoder is codec/coef/encode/shuffle_zstd_encoder.cc).
//
// The 2N float32 values, in array order, are split into four byte planes
// (plane b holds byte b of every value's little-endian encoding), planes
// concatenated 0..3, and that 8N-byte block is one zstd frame. Shuffling puts
// the predictable sign/exponent bytes together, which is what lets zstd beat
// its plain-float figure by ~3 bits per coefficient.
//
// Payload: u32 L, then L bytes holding exactly one zstd frame whose header
// declares a content size of exactly 8N, then zero padding (spec §3.4).
#include <zstd.h>

#include <string>

#include "codec/coef/coef_internal.h"

namespace csrbf {
Result<std::vector<float>> DecodeShuffleZstd(ByteView payload, uint64_t offset, uint32_t n) {
  ByteReader r(payload, offset, "COEF payload");
  CSRBF_ASSIGN_OR_RETURN(const uint32_t len, r.ReadU32());  // spec §10.6
  const uint64_t frame_offset = r.offset();
  CSRBF_ASSIGN_OR_RETURN(const ByteView frame, r.ReadBytes(len));
  for (size_t i = r.position(); i < payload.size(); ++i) {
    if (payload[i] != 0) {
      return Status(ErrorCode::kCorrupt, "COEF payload: nonzero byte in the padding after the zstd frame",
                    offset + i);
    }
  }
  const uint64_t expected = uint64_t{n} * 8;
  const unsigned long long declared = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR) {
    return Status(ErrorCode::kCorrupt, "COEF payload: not a zstd frame", frame_offset);
  }
  if (declared != expected) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: zstd frame must declare a content size of 8N = " +
                      std::to_string(expected) + " bytes",
                  frame_offset);
  }
  // One frame, nothing after it: the frame must fill the declared length.
  const size_t frame_size = ZSTD_findFrameCompressedSize(frame.data(), frame.size());
  if (ZSTD_isError(frame_size) || frame_size != frame.size()) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: the zstd length field does not match one whole frame",
                  frame_offset);
  }
  // n <= kSpecMaxPoints (checked by DecodeCoefficients), so 8N < 2^28 fits size_t.
  Bytes planes(static_cast<size_t>(expected));
  const size_t got = ZSTD_decompress(planes.data(), planes.size(), frame.data(), frame.size());
  if (ZSTD_isError(got) || got != expected) {
    return Status(ErrorCode::kCorrupt,
                  std::string("COEF payload: zstd frame does not decode to 8N bytes") +
                      (ZSTD_isError(got) ? std::string(": ") + ZSTD_getErrorName(got) : ""),
                  frame_offset);
  }
  const size_t count = size_t{n} * 2;
  std::vector<float> out(count);
  for (size_t i = 0; i < count; ++i) {
    uint32_t u = 0;
    for (size_t b = 0; b < 4; ++b) u |= uint32_t{planes[b * count + i]} << (8 * b);
    if ((u & 0x7F800000u) == 0x7F800000u) {
      return Status(ErrorCode::kCorrupt,
                    "COEF payload: coefficient " + std::to_string(i) + " is Inf or NaN",
                    frame_offset);
    }
    out[i] = BitsFloat(u);
  }
  return out;
}

}  // namespace csrbf
