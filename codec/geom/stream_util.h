// Helpers every geometry stream shares: the spec §3.4 minimum payload size and
// order-0 adaptive coding of fixed-width unsigned values (spec §8.2, §9.2).
#ifndef CSRBF_CODEC_GEOM_STREAM_UTIL_H_
#define CSRBF_CODEC_GEOM_STREAM_UTIL_H_

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "codec/entropy/range_decoder.h"
#include "csrbf/bytes.h"
#include "csrbf/status.h"

namespace csrbf::geom {

// spec §3.4: ceil(count / 8).
inline uint64_t MinimumPayloadSize(uint64_t count) { return (count + 7) / 8; }

// Appends zero bytes up to the minimum size (spec §3.4, §6.6).
inline void PadToMinimum(Bytes* b, size_t count) {
  // ceil(count / 8) of a size_t count fits size_t.
  const auto minimum = static_cast<size_t>(MinimumPayloadSize(count));
  if (b->size() < minimum) b->resize(minimum, 0);
}

// kCorrupt unless payload.size() >= ceil(count / 8) (spec §3.4); checked
// before any per-point allocation so that memory is bounded by the input.
Status CheckMinimumPayload(ByteView payload, uint64_t count, uint64_t payload_offset,
                           std::string_view what);

// Order-0 adaptive model of an n-bit unsigned value, 1 <= n <= 24 (spec §8.2):
// the top min(n, 8) bits are a binary tree of models (the model of a bit is
// chosen by the bits above it), each lower bit has one model per bit position.
class UIntModel {
 public:
  explicit UIntModel(int nbits);
  // Defined on the encoder side (codec/geom/encode/uint_model_encoder.cc).
  void Encode(RangeEncoder& enc, uint32_t v);
  uint32_t Decode(RangeDecoder& dec);

 private:
  int nbits_;
  int tree_bits_;
  std::vector<BinaryModel> tree_;  // 2^tree_bits_ entries, index 1.. used
  std::vector<BinaryModel> low_;   // one per lower bit
};

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_STREAM_UTIL_H_
