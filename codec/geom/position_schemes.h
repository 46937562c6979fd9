// Internal entry points of the two POSN schemes (spec §8.2, §8.3). Arguments
// are validated by position_coder.cc before these are called.
#ifndef CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_
#define CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_

#include <cstdint>
#include <span>
#include <vector>

#include "codec/entropy/range_coder.h"
#include "csrbf/position_coder.h"

namespace csrbf::geom {

void EncodePaperPositions(int bits, std::span<const Cell> cells, RangeEncoder& enc);
Status DecodePaperPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out);

// `sorted` must be distinct and in Morton order.
void EncodeSetPositions(int bits, std::span<const Cell> sorted, RangeEncoder& enc);
// Output in Morton order.
Status DecodeSetPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_
