// spec §4.1: the HEAD payload, written (encoder side; the parser and the
// validation are format/header.cc).
#include "csrbf/bytes.h"
#include "csrbf/header.h"

namespace csrbf {

Bytes SerializeHeader(const Header& h) {
  Bytes out;
  out.reserve(kHeaderPayloadSizeV1);
  ByteWriter w(&out);
  w.WriteU32(h.required_features);
  w.WriteU32(h.optional_features);
  w.WriteU32(h.point_count);
  w.WriteU32(h.center_count);
  w.WriteU8(uint8_t(h.kernel));
  w.WriteU8(uint8_t(h.position_scheme));
  w.WriteU8(h.position_bits);
  w.WriteU8(uint8_t(h.normal_scheme));
  w.WriteU8(h.normal_bits);
  w.WriteU8(uint8_t(h.coefficient_mode));
  w.WriteU8(h.coefficient_bits);
  w.WriteU8(h.ppm_order);
  w.WriteU8(uint8_t(h.offsurface_rule));
  for (int i = 0; i < 7; ++i) w.WriteU8(0);  // reserved
  w.WriteF64(h.sigma);
  w.WriteF64(h.delta);
  for (int a = 0; a < 3; ++a) w.WriteF64(h.bbox_min[a]);
  for (int a = 0; a < 3; ++a) w.WriteF64(h.bbox_extent[a]);
  return out;
}

}  // namespace csrbf
