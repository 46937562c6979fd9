// Internal decoding entry points of the two POSN schemes (spec §8.2, §8.3)
// and the argument check both directions share; the encoding ones are in
// codec/geom/encode/position_schemes_encode.h. Arguments are validated by
// position_coder.cc (and position_encoder.cc) before these are called.
#ifndef CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_
#define CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/entropy/range_decoder.h"
#include "csrbf/limits.h"
#include "csrbf/position_coder.h"
#include "csrbf/status.h"

namespace csrbf::geom {

// kInvalidArgument unless 1 <= bits <= 24 (spec §8).
inline Status CheckPositionBits(int bits) {
  if (bits < kSpecMinPositionBits || bits > kSpecMaxPositionBits) {
    return Status(ErrorCode::kInvalidArgument,
                  "position bits " + std::to_string(bits) + " not in 1..24");
  }
  return Status::Ok();
}

Status DecodePaperPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out);

// Output in Morton order.
Status DecodeSetPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_POSITION_SCHEMES_H_
