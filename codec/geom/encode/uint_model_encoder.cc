// spec §8.2: the encoding half of UIntModel (codec/geom/stream_util.h).
#include "codec/entropy/encode/range_encoder.h"
#include "codec/geom/stream_util.h"

namespace csrbf::geom {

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

}  // namespace csrbf::geom
