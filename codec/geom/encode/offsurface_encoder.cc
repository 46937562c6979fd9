// spec §7: the OFFS stream, encoding half (models as in
// codec/geom/offsurface_coder.cc).
#include <string>

#include "codec/entropy/encode/range_encoder.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "csrbf/offsurface_coder.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Result<Bytes> EncodeHalvingsUnguarded(std::span<const uint8_t> h) {
  if (h.empty() || h.size() > kSpecMaxPoints) {
    return Status(ErrorCode::kInvalidArgument, "EncodeHalvings: need 1..2^24 values");
  }
  std::vector<FrequencyModel> models(4, FrequencyModel(4));
  RangeEncoder enc;
  uint8_t prev = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    if (h[i] > kMaxHalvings) {
      return Status(ErrorCode::kInvalidArgument, "EncodeHalvings: h[" + std::to_string(i) + "] > 3");
    }
    enc.EncodeSymbol(models[prev], h[i]);
    prev = h[i];
  }
  Bytes out = enc.Finish();
  geom::PadToMinimum(&out, h.size());
  return out;
}

}  // namespace

Result<Bytes> EncodeHalvings(std::span<const uint8_t> h) {
  return GuardApi("EncodeHalvings", [&] { return EncodeHalvingsUnguarded(h); });
}

}  // namespace csrbf
