#include "codec/geom/stream_util.h"

#include <string>

namespace csrbf::geom {

Status CheckMinimumPayload(ByteView payload, uint64_t count, uint64_t payload_offset,
                           std::string_view what) {
  if (payload.size() < MinimumPayloadSize(count)) {
    return Status(ErrorCode::kCorrupt,
                  std::string(what) + ": payload of " + std::to_string(payload.size()) +
                      " bytes is shorter than ceil(N/8) = " +
                      std::to_string(MinimumPayloadSize(count)) + " (spec §3.4)",
                  payload_offset);
  }
  return Status::Ok();
}

UIntModel::UIntModel(int nbits)
    : nbits_(nbits),
      tree_bits_(nbits < 8 ? nbits : 8),
      tree_(size_t{1} << tree_bits_),
      low_(nbits - tree_bits_) {}

// spec §8.2: tree bits first (most significant first), then the low bits.
void UIntModel::Encode(RangeEncoder& enc, uint32_t v) {
  uint32_t node = 1;
  for (int i = nbits_ - 1; i >= nbits_ - tree_bits_; --i) {
    const int bit = (v >> i) & 1;
    enc.EncodeBit(tree_[node], bit);
    node = (node << 1) | bit;
  }
  for (int i = nbits_ - tree_bits_ - 1; i >= 0; --i) enc.EncodeBit(low_[i], (v >> i) & 1);
}

uint32_t UIntModel::Decode(RangeDecoder& dec) {
  uint32_t node = 1;
  for (int i = 0; i < tree_bits_; ++i) node = (node << 1) | dec.DecodeBit(tree_[node]);
  uint32_t v = node - (1u << tree_bits_);
  for (int i = nbits_ - tree_bits_ - 1; i >= 0; --i) v = (v << 1) | dec.DecodeBit(low_[i]);
  return v;
}

}  // namespace csrbf::geom
