// spec §10.3: the lossless PPM coefficient coder.
//
// The payload starts with one byte K, the prediction's iteration count.
// K = 0 (no prediction) symbolizes each float32 x with bits u as below; with
// K >= 1 the decoder first predicts every value from the geometry
// (coef_prediction.h, spec §10.12) and the coder codes the difference of the
// monotone integer images of the value and of its prediction (CodeResidual).
//
// K = 0 symbolization of one float32 x with bits u (spec §10.3.2):
//   head  = u >> 23           sign and biased exponent, 9 bits (A = 512);
//                              exponent 255 (Inf/NaN) never occurs
//   high  = (u >> 21) & 3     top kMantissaHighBits = 2 mantissa bits, MSB
//                              first, each with an adaptive binary model in a
//                              bit tree indexed by (class, exponent)
//   low   = u & 0x1FFFFF      21 raw (bypass) bits
// The head goes through the order-k PPM model (ppm_model.h). Measured on
// fitted bunny coefficients (coef_bench, N = 2,000 / 5,000 / 10,000): 2, 4, 6
// and 8 modelled bits give 25.309 / 25.314 / 25.324 / 25.333 bits per
// coefficient at N = 5,000 (k = 1): the mantissa below the exponent is
// nearly uniform and modelling more bits only pays learning cost.
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "codec/coef/ppm_model.h"
#include "codec/entropy/range_coder.h"

namespace csrbf {
namespace {

constexpr int kMantissaHighBits = 2;
constexpr int kMantissaLowBits = 23 - kMantissaHighBits;
constexpr uint32_t kHeadAlphabet = 512;

class MantissaModels {
 public:
  MantissaModels() : models_(2 * 256 * (1u << kMantissaHighBits)) {}
  BinaryModel* Tree(int cls, uint32_t exponent) {
    return &models_[(uint32_t(cls) * 256 + exponent) << kMantissaHighBits];
  }

 private:
  std::vector<BinaryModel> models_;
};

// spec §10.3.3: the residual symbolization. Head h = L (r >= 0) or 33 + L
// (r < 0) with L the bit length of |r| (0..32, h = 33 impossible), through
// the PPM model; then the L - 1 bits of |r| below its leading 1: the first
// kResidualModelled with the bit tree of (class, L), the rest raw.
constexpr uint32_t kResidualAlphabet = 66;
constexpr int kResidualModelled = 3;

class ResidualModels {
 public:
  ResidualModels() : models_(2 * 33 * (1u << kResidualModelled)) {}
  BinaryModel* Tree(int cls, int length) {
    return &models_[(uint32_t(cls) * 33 + uint32_t(length)) << kResidualModelled];
  }

 private:
  std::vector<BinaryModel> models_;
};

// Order-preserving map of binary32 bit patterns to unsigned integers (-0 just
// below +0), and its inverse.
uint32_t Monotone(uint32_t u) { return (u & 0x80000000u) ? ~u : (u | 0x80000000u); }
uint32_t Unmonotone(uint32_t v) { return (v & 0x80000000u) ? (v ^ 0x80000000u) : ~v; }

Bytes EncodePlain(std::span<const float> lambda, int order) {
  const size_t n = lambda.size() / 2;
  PpmModel ppm(kHeadAlphabet, order, lambda.size());
  MantissaModels mant;
  RangeEncoder enc;
  for (size_t t = 0; t < lambda.size(); ++t) {
    const int cls = int(t & 1);
    const uint32_t u = FloatBits(lambda[InterleavedIndex(t, n)]);
    const uint32_t head = u >> 23;
    ppm.Encode(enc, cls, head);
    BinaryModel* tree = mant.Tree(cls, head & 255);
    uint32_t node = 1;
    for (int b = 22; b >= 23 - kMantissaHighBits; --b) {
      const int bit = int((u >> b) & 1);
      enc.EncodeBit(tree[node], bit);
      node = 2 * node + uint32_t(bit);
    }
    enc.EncodeBits(u & ((1u << kMantissaLowBits) - 1), kMantissaLowBits);
  }
  Bytes out{0};
  const Bytes coded = enc.Finish();
  out.insert(out.end(), coded.begin(), coded.end());
  return out;
}

Bytes EncodePredicted(std::span<const float> lambda, int order, int iterations,
                      const std::vector<float>& prediction) {
  const size_t n = lambda.size() / 2;
  PpmModel ppm(kResidualAlphabet, order, lambda.size());
  ResidualModels res;
  RangeEncoder enc;
  for (size_t t = 0; t < lambda.size(); ++t) {
    const int cls = int(t & 1);
    const int64_t r = int64_t(Monotone(FloatBits(lambda[InterleavedIndex(t, n)]))) -
                      int64_t(Monotone(FloatBits(prediction[t])));
    const uint64_t mag = uint64_t(r < 0 ? -r : r);
    const int length = int(std::bit_width(mag));
    ppm.Encode(enc, cls, uint32_t(r < 0 ? 33 + length : length));
    if (length >= 2) {
      const int below = length - 1;
      const int modelled = std::min(below, kResidualModelled);
      BinaryModel* tree = res.Tree(cls, length);
      uint32_t node = 1;
      for (int b = below - 1; b >= below - modelled; --b) {
        const int bit = int((mag >> b) & 1);
        enc.EncodeBit(tree[node], bit);
        node = 2 * node + uint32_t(bit);
      }
      const int raw = below - modelled;
      enc.EncodeBits(uint32_t(mag & ((uint64_t{1} << raw) - 1)), raw);
    }
  }
  Bytes out{uint8_t(iterations)};
  const Bytes coded = enc.Finish();
  out.insert(out.end(), coded.begin(), coded.end());
  return out;
}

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

Bytes EncodePpmFloats(std::span<const float> lambda, int order, const CoefficientGeometry& g,
                      int iterations) {
  const size_t n = lambda.size() / 2;
  Bytes best = EncodePlain(lambda, order);
  if (iterations < 0) iterations = kDefaultPredictionIterations;
  iterations = std::min(iterations, kMaxPredictionIterations);
  if (n == 0 || iterations == 0 || !g.complete(n)) return best;
  uint64_t pairs = 0;
  auto prediction =
      PredictCoefficients(g, uint32_t(n), iterations, ~uint64_t{0} / 4, &pairs);
  if (!prediction.ok()) return best;
  Bytes predicted = EncodePredicted(lambda, order, iterations, *prediction);
  // spec §10.12.4: the decoder allows kPredictionPairsPerByte pairs per byte
  // of the (padded) payload.
  // and a predicted payload holds at least one byte per 4 coefficients
  // (zero padding, spec §6.6, makes it so).
  const uint64_t min_size = (2 * n + kPredictionCoefficientsPerByte - 1) / kPredictionCoefficientsPerByte;
  if (predicted.size() < min_size) predicted.resize(min_size, 0);
  if (predicted.size() < best.size() && pairs <= kPredictionPairsPerByte * predicted.size()) {
    best = std::move(predicted);
  }
  return best;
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
