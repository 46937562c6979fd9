// spec §8.2: the paper's scheme, encoding half (codec/geom/position_paper.cc).
#include "codec/geom/encode/position_schemes_encode.h"
#include "codec/geom/stream_util.h"

namespace csrbf::geom {

void EncodePaperPositions(int bits, std::span<const Cell> cells, RangeEncoder& enc) {
  UIntModel mx(bits), my(bits), mz(bits);
  for (const Cell& c : cells) {
    mx.Encode(enc, c.x);
    my.Encode(enc, c.y);
    mz.Encode(enc, c.z);
  }
}

}  // namespace csrbf::geom
