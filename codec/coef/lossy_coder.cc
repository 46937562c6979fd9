// spec §10.7 and §10.8: the two lossy modes, decoding half (models in
// lossy_model.h, encoders in encode/lossy_encoder.cc).
//
// Both quantizers are written in binary64 with no fused operations, in the
// order given here and in the spec, so the decoder's floats equal the
// encoder's `decoded` output bit for bit.
#include <algorithm>
#include <cmath>
#include <string>

#include "codec/coef/coef_internal.h"
#include "codec/coef/lossy_model.h"
#include "codec/coef/ppm_model.h"
#include "codec/entropy/range_decoder.h"

namespace csrbf {
namespace {

constexpr int kMinStepExponent = -200;

Status CorruptAt(const RangeDecoder& dec, uint64_t offset, const std::string& what) {
  CSRBF_RETURN_IF_ERROR(dec.status());
  return Status(ErrorCode::kCorrupt, "COEF payload: " + what, offset + dec.bytes_consumed());
}

}  // namespace

Result<std::vector<float>> DecodeLossyUniform(ByteView payload, uint64_t offset, uint32_t n,
                                              int bits) {
  ByteReader r(payload, offset, "COEF payload");
  CSRBF_ASSIGN_OR_RETURN(const float lo, r.ReadF32());  // spec §10.7
  CSRBF_ASSIGN_OR_RETURN(const float hi, r.ReadF32());
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: lossy range must be finite with min <= max", offset);
  }
  const double step = UniformStep(lo, hi, bits);
  const size_t count = size_t{n} * 2;
  std::vector<float> out(count);
  const int model_bits = std::min(bits, kUniformModelBits);
  std::vector<BinaryModel> models(2u << model_bits);
  RangeDecoder dec(payload.subspan(8), offset + 8, "COEF payload");
  for (size_t t = 0; t < count; ++t) {
    BinaryModel* tree = &models[(t & 1) << model_bits];
    uint32_t node = 1;
    for (int b = 0; b < model_bits; ++b) node = 2 * node + uint32_t(dec.DecodeBit(tree[node]));
    const uint32_t q = (node - (1u << model_bits)) << (bits - model_bits) |
                       dec.DecodeBits(bits - model_bits);
    out[InterleavedIndex(t, n)] = UniformDequant(lo, step, q);
    if ((t & 255) == 255 && !dec.ok()) return dec.status();
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

Result<std::vector<float>> DecodeLossyAdaptive(ByteView payload, uint64_t offset, uint32_t n,
                                               int bits) {
  ByteReader r(payload, offset, "COEF payload");
  CSRBF_ASSIGN_OR_RETURN(const uint16_t raw_s, r.ReadU16());  // spec §10.8
  const int s = int16_t(raw_s);
  if (s < kMinStepExponent || s > 128 - bits) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: step exponent " + std::to_string(s) + " outside [" +
                      std::to_string(kMinStepExponent) + ", " + std::to_string(128 - bits) + "]",
                  offset);
  }
  const size_t count = size_t{n} * 2;
  std::vector<float> out(count);
  PpmModel ppm(kAdaptiveAlphabet, kAdaptiveOrder, count);
  std::vector<BinaryModel> models(2 * 32 << kAdaptiveHighBits);
  RangeDecoder dec(payload.subspan(2), offset + 2, "COEF payload");
  for (size_t t = 0; t < count; ++t) {
    const int cls = int(t & 1);
    const uint32_t head = ppm.Decode(dec, cls);
    const bool neg = (head >> 5) != 0;
    const int len = int(head & 31);
    if (len > bits || (neg && len == 0)) {
      return CorruptAt(dec, offset + 2,
                       "quantized coefficient " + std::to_string(InterleavedIndex(t, n)) +
                           " has an impossible sign/length symbol " + std::to_string(head));
    }
    uint32_t mag = len == 0 ? 0 : 1;
    if (len > 1) {
      const int rest = len - 1;
      const int hi = std::min(rest, kAdaptiveHighBits);
      BinaryModel* tree = &models[(uint32_t(cls) * 32 + uint32_t(len)) << kAdaptiveHighBits];
      uint32_t node = 1;
      for (int b = 0; b < hi; ++b) node = 2 * node + uint32_t(dec.DecodeBit(tree[node]));
      mag = (1u << hi | (node - (1u << hi))) << (rest - hi) | dec.DecodeBits(rest - hi);
    }
    out[InterleavedIndex(t, n)] = float(std::ldexp(neg ? -double(mag) : double(mag), s));
    if ((t & 255) == 255 && !dec.ok()) return dec.status();
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

}  // namespace csrbf
