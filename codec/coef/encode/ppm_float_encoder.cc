// spec §10.3: the lossless PPM coefficient coder, encoding half (the
// symbolization is described in codec/coef/ppm_float_model.h).
#include <algorithm>
#include <bit>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "codec/coef/encode/coef_encoders.h"
#include "codec/coef/ppm_float_model.h"
#include "codec/coef/ppm_model.h"
#include "codec/entropy/encode/range_encoder.h"

namespace csrbf {
namespace {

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

}  // namespace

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

}  // namespace csrbf
