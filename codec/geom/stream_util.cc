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
      low_(static_cast<size_t>(nbits - tree_bits_)) {}  // tree_bits_ <= nbits: not negative

uint32_t UIntModel::Decode(RangeDecoder& dec) {
  uint32_t node = 1;
  for (int i = 0; i < tree_bits_; ++i) node = dec.DecodeNextBit(node, tree_[node]);
  uint32_t v = node - (1u << tree_bits_);
  for (size_t i = low_.size(); i-- > 0;) v = dec.DecodeNextBit(v, low_[i]);
  return v;
}

}  // namespace csrbf::geom
