// spec §10.6: the fast lossless mode, encoding half (the layout is described
// in codec/coef/shuffle_zstd_coder.cc).
#include <zstd.h>

#include <string>

#include "codec/coef/coef_internal.h"
#include "codec/coef/encode/coef_encoders.h"

namespace csrbf {
namespace {
// Level 3, measured on the shuffled bunny coefficients (N = 5,000): level 1
// 27.63 bits/coef at 489 MB/s, 3: 27.38 at 445, 6: 26.66 at 134, 9: 26.70 at
// 91, 19: 26.11 at 5.8. The PPM mode gives 25.31 at ~47 MB/s, so every level
// slower than ~6 is beaten on both axes; this mode exists for speed. The
// decoder accepts any level.
constexpr int kZstdLevel = 3;
}  // namespace

Result<Bytes> EncodeShuffleZstd(std::span<const float> lambda) {
  const size_t count = lambda.size();
  Bytes planes(4 * count);
  for (size_t i = 0; i < count; ++i) {
    const uint32_t u = FloatBits(lambda[i]);
    for (int b = 0; b < 4; ++b) planes[b * count + i] = uint8_t(u >> (8 * b));
  }
  Bytes out(4 + ZSTD_compressBound(planes.size()));
  const size_t z = ZSTD_compress(out.data() + 4, out.size() - 4, planes.data(), planes.size(),
                                 kZstdLevel);
  if (ZSTD_isError(z)) {
    return Status(ErrorCode::kInvalidArgument,
                  std::string("COEF: zstd compression failed: ") + ZSTD_getErrorName(z));
  }
  StoreLE32(out.data(), uint32_t(z));
  out.resize(4 + z);
  return out;
}

}  // namespace csrbf
