// spec §10.3: the lossless PPM coefficient coder, decoding half (the
// symbolization both halves share is described in codec/coef/ppm_float_model.h;
// the encoder is codec/coef/encode/ppm_float_encoder.cc).
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "codec/coef/ppm_float_model.h"
#include "codec/coef/ppm_model.h"
#include "codec/entropy/range_decoder.h"

namespace csrbf {
namespace {

Result<std::vector<float>> DecodePlain(ByteView payload, uint64_t offset, uint32_t n, int order) {
  const size_t count = size_t{n} * 2;
  std::vector<float> out(count);
  PpmModel ppm(kHeadAlphabet, order, count);
  MantissaModels mant;
  RangeDecoder dec(payload, offset, "COEF payload");
  for (size_t t = 0; t < count; ++t) {
    const int cls = int(t & 1);
    const uint32_t head = ppm.Decode(dec, cls);
    if ((head & 255) == 255) {
      CSRBF_RETURN_IF_ERROR(dec.status());
      return Status(ErrorCode::kCorrupt,
                    "COEF payload: coefficient " + std::to_string(InterleavedIndex(t, n)) +
                        " decodes to exponent 255 (Inf/NaN), which the encoder never writes",
                    offset + dec.bytes_consumed());
    }
    BinaryModel* tree = mant.Tree(cls, head & 255);
    uint32_t node = 1;
    for (int b = 0; b < kMantissaHighBits; ++b) node = 2 * node + uint32_t(dec.DecodeBit(tree[node]));
    const uint32_t high = node - (1u << kMantissaHighBits);
    const uint32_t low = dec.DecodeBits(kMantissaLowBits);
    out[InterleavedIndex(t, n)] = BitsFloat(head << 23 | high << kMantissaLowBits | low);
    // Bound the work a truncated stream can cause: stop at the first overrun.
    if ((t & 255) == 255 && !dec.ok()) return dec.status();
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

Result<std::vector<float>> DecodePredicted(ByteView payload, uint64_t offset, uint32_t n,
                                           int order, const std::vector<float>& prediction) {
  const size_t count = size_t{n} * 2;
  std::vector<float> out(count);
  PpmModel ppm(kResidualAlphabet, order, count);
  ResidualModels res;
  RangeDecoder dec(payload, offset, "COEF payload");
  for (size_t t = 0; t < count; ++t) {
    const int cls = int(t & 1);
    const uint32_t head = ppm.Decode(dec, cls);
    const bool negative = head >= 33;
    const int length = int(negative ? head - 33 : head);
    uint64_t mag = length == 0 ? 0 : 1;
    if (length >= 2) {
      const int below = length - 1;
      const int modelled = std::min(below, kResidualModelled);
      BinaryModel* tree = res.Tree(cls, length);
      uint32_t node = 1;
      for (int b = 0; b < modelled; ++b) node = 2 * node + uint32_t(dec.DecodeBit(tree[node]));
      mag = (uint64_t{node} << (below - modelled)) | dec.DecodeBits(below - modelled);
    }
    const int64_t v = int64_t(Monotone(FloatBits(prediction[t]))) +
                      (negative ? -int64_t(mag) : int64_t(mag));
    const uint32_t u = Unmonotone(uint32_t(v));
    if ((negative && length == 0) || v < 0 || v > int64_t{0xFFFFFFFF} ||
        ((u >> 23) & 255) == 255) {
      CSRBF_RETURN_IF_ERROR(dec.status());
      return Status(ErrorCode::kCorrupt,
                    "COEF payload: coefficient " + std::to_string(InterleavedIndex(t, n)) +
                        " decodes to an impossible residual (a negative zero, a value "
                        "outside binary32, or Inf/NaN)",
                    offset + dec.bytes_consumed());
    }
    out[InterleavedIndex(t, n)] = BitsFloat(u);
    if ((t & 255) == 255 && !dec.ok()) return dec.status();
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

}  // namespace

bool CoefficientGeometry::complete(size_t point_count) const {
  return centers.size() == 2 * point_count && targets.size() == 2 * point_count &&
         std::isfinite(sigma) && sigma > 0 && uint8_t(kernel) <= 3;
}

Result<std::vector<float>> DecodePpmFloats(ByteView payload, uint64_t offset, uint32_t n,
                                           int order, const CoefficientGeometry& g) {
  if (payload.empty()) {
    return Status(ErrorCode::kTruncated, "COEF payload: no iteration-count byte", offset);
  }
  const int iterations = payload[0];
  if (iterations == 0) return DecodePlain(payload.subspan(1), offset + 1, n, order);
  if (iterations > kMaxPredictionIterations) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: prediction iteration count " + std::to_string(iterations) +
                      " above " + std::to_string(kMaxPredictionIterations),
                  offset);
  }
  if (!g.complete(n)) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: a predicted stream needs the decoded geometry (positions, "
                  "normals, sigma, delta), which is missing or invalid",
                  offset);
  }
  if (payload.size() < (2 * uint64_t{n} + kPredictionCoefficientsPerByte - 1) /
                           kPredictionCoefficientsPerByte) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: a predicted stream must hold at least one byte per " +
                      std::to_string(kPredictionCoefficientsPerByte) +
                      " coefficients (spec §10.12.4)",
                  offset);
  }
  auto prediction = PredictCoefficients(g, n, iterations, kPredictionPairsPerByte * payload.size());
  if (!prediction.ok()) {
    return Status(prediction.status().code(), prediction.status().message(), offset);
  }
  return DecodePredicted(payload.subspan(1), offset + 1, n, order, *prediction);
}

}  // namespace csrbf
