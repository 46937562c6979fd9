// spec §10.7 and §10.8: the two lossy modes, encoding half. The quantizers
// are written in binary64 with no fused operations, in the order given here
// and in the spec, so `decoded` equals the decoder's floats bit for bit.
#include <algorithm>
#include <bit>
#include <cmath>

#include "codec/coef/coef_internal.h"
#include "codec/coef/encode/coef_encoders.h"
#include "codec/coef/lossy_model.h"
#include "codec/coef/ppm_model.h"
#include "codec/entropy/encode/range_encoder.h"

namespace csrbf {

Bytes EncodeLossyUniform(std::span<const float> lambda, int bits, std::vector<float>* decoded) {
  const size_t n = lambda.size() / 2;
  float lo = 0, hi = 0;
  if (!lambda.empty()) {
    const auto [mn, mx] = std::minmax_element(lambda.begin(), lambda.end());
    lo = *mn;
    hi = *mx;
  }
  const double step = UniformStep(lo, hi, bits);
  const uint32_t qmax = (uint32_t{1} << bits) - 1;
  Bytes out;
  ByteWriter w(&out);
  w.WriteF32(lo);  // spec §10.7
  w.WriteF32(hi);
  const int model_bits = std::min(bits, kUniformModelBits);
  std::vector<BinaryModel> models(2u << model_bits);
  RangeEncoder enc;
  if (decoded) decoded->assign(lambda.size(), 0.0f);
  for (size_t t = 0; t < lambda.size(); ++t) {
    const size_t i = InterleavedIndex(t, n);
    uint32_t q = 0;
    if (step > 0) {
      const double v = std::floor((double(lambda[i]) - double(lo)) / step + 0.5);
      q = uint32_t(std::clamp(v, 0.0, double(qmax)));
    }
    if (decoded) (*decoded)[i] = UniformDequant(lo, step, q);
    BinaryModel* tree = &models[(t & 1) << model_bits];
    uint32_t node = 1;
    for (int b = bits - 1; b >= bits - model_bits; --b) {
      const int bit = int((q >> b) & 1);
      enc.EncodeBit(tree[node], bit);
      node = 2 * node + uint32_t(bit);
    }
    enc.EncodeBits(q & ((uint32_t{1} << (bits - model_bits)) - 1), bits - model_bits);
  }
  const Bytes coded = enc.Finish();
  w.WriteBytes(coded);
  return out;
}

// spec §10.8: s = min(E - (B - 1), 128 - B) where max|lambda| = f 2^E,
// f in [0.5, 1); -149 for an all-zero array. For E <= 127, |lambda| / 2^s <
// 2^(B-1), so |q| <= 2^(B-1) and the error is at most 2^(s-1). Only when
// max|lambda| >= 2^127 (s = 128 - B) can rounding reach 2^B; there |q| is
// clamped to 2^B - 1, so that (2^B - 1) 2^s <= FLT_MAX stays finite.
Bytes EncodeLossyAdaptive(std::span<const float> lambda, int bits, std::vector<float>* decoded) {
  const size_t n = lambda.size() / 2;
  float m = 0;
  for (float x : lambda) m = std::max(m, std::fabs(x));
  int s = -149;
  if (m > 0) {
    int e = 0;
    std::frexp(m, &e);
    s = std::min(e - (bits - 1), 128 - bits);
  }
  Bytes out;
  ByteWriter w(&out);
  w.WriteU16(uint16_t(int16_t(s)));
  PpmModel ppm(kAdaptiveAlphabet, kAdaptiveOrder, lambda.size());
  std::vector<BinaryModel> models(2 * 32 << kAdaptiveHighBits);
  RangeEncoder enc;
  if (decoded) decoded->assign(lambda.size(), 0.0f);
  for (size_t t = 0; t < lambda.size(); ++t) {
    const size_t i = InterleavedIndex(t, n);
    const int cls = int(t & 1);
    const double a = std::floor(std::ldexp(double(std::fabs(lambda[i])), -s) + 0.5);
    const uint32_t mag = uint32_t(std::min(a, std::ldexp(1.0, bits) - 1));
    const bool neg = std::signbit(lambda[i]) && mag != 0;
    const int len = std::bit_width(mag);
    if (decoded) (*decoded)[i] = float(std::ldexp(neg ? -double(mag) : double(mag), s));
    ppm.Encode(enc, cls, uint32_t(neg) << 5 | uint32_t(len));
    if (len <= 1) continue;
    const int rest = len - 1;
    const int hi = std::min(rest, kAdaptiveHighBits);
    BinaryModel* tree = &models[(uint32_t(cls) * 32 + uint32_t(len)) << kAdaptiveHighBits];
    uint32_t node = 1;
    for (int b = rest - 1; b >= rest - hi; --b) {
      const int bit = int((mag >> b) & 1);
      enc.EncodeBit(tree[node], bit);
      node = 2 * node + uint32_t(bit);
    }
    enc.EncodeBits(mag & ((1u << (rest - hi)) - 1), rest - hi);
  }
  const Bytes coded = enc.Finish();
  w.WriteBytes(coded);
  return out;
}

}  // namespace csrbf
