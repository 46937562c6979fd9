// spec §8.2: the paper's scheme, cells in the encoder's order, each coordinate
// an order-0 adaptive V-bit value (one model per axis), x then y then z.
#include "codec/geom/position_schemes.h"
#include "codec/geom/stream_util.h"

namespace csrbf::geom {

Status DecodePaperPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out) {
  UIntModel mx(bits), my(bits), mz(bits);
  out->resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    Cell& c = (*out)[i];
    c.x = mx.Decode(dec);
    c.y = my.Decode(dec);
    c.z = mz.Decode(dec);
    if ((i & 1023) == 1023 && !dec.ok()) return dec.status();
  }
  return dec.status();
}

}  // namespace csrbf::geom
