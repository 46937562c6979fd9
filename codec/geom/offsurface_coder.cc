// spec §7: the OFFS stream, decoding half.
#include "csrbf/offsurface_coder.h"

#include <string>

#include "codec/entropy/range_decoder.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {

// spec §7: four frequency models over {0,1,2,3} (default increment and
// limit), the one used for h_i chosen by h_{i-1} (h_{-1} = 0); the encoding
// half is codec/geom/encode/offsurface_encoder.cc.
namespace {

Result<std::vector<uint8_t>> DecodeHalvingsUnguarded(uint32_t count, ByteView payload,
                                            uint64_t payload_offset) {
  if (count < 1 || count > kSpecMaxPoints) {
    return Status(ErrorCode::kInvalidArgument, "DecodeHalvings: count not in 1..2^24");
  }
  CSRBF_RETURN_IF_ERROR(geom::CheckMinimumPayload(payload, count, payload_offset, "OFFS"));
  std::vector<FrequencyModel> models(4, FrequencyModel(4));
  RangeDecoder dec(payload, payload_offset, "OFFS payload");
  std::vector<uint8_t> h(count);
  uint8_t prev = 0;
  for (uint32_t i = 0; i < count && dec.ok(); ++i) {
    h[i] = static_cast<uint8_t>(dec.DecodeSymbol(models[prev]));
    prev = h[i];
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return h;
}

}  // namespace

Result<std::vector<uint8_t>> DecodeHalvings(uint32_t count, ByteView payload,
                                            uint64_t payload_offset) {
  return GuardApi("DecodeHalvings", [&] { return DecodeHalvingsUnguarded(count, payload, payload_offset); });
}

}  // namespace csrbf
