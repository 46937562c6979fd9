// Internal encoding entry points of the two POSN schemes (spec §8.2, §8.3),
// the mirror of codec/geom/position_schemes.h. Arguments are validated by
// position_encoder.cc before these are called.
#ifndef CSRBF_CODEC_GEOM_ENCODE_POSITION_SCHEMES_ENCODE_H_
#define CSRBF_CODEC_GEOM_ENCODE_POSITION_SCHEMES_ENCODE_H_

#include <span>

#include "codec/entropy/encode/range_encoder.h"
#include "csrbf/position_coder.h"

namespace csrbf::geom {

void EncodePaperPositions(int bits, std::span<const Cell> cells, RangeEncoder& enc);
// `sorted` must be distinct and in Morton order.
void EncodeSetPositions(int bits, std::span<const Cell> sorted, RangeEncoder& enc);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_ENCODE_POSITION_SCHEMES_ENCODE_H_
