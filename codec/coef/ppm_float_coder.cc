// spec §10.3: the lossless PPM coefficient coder.
//
// Symbolization of one float32 x with bits u (spec §10.3):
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
#include <string>
#include <vector>

#include "codec/coef/coef_internal.h"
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

}  // namespace

Bytes EncodePpmFloats(std::span<const float> lambda, int order) {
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
  return enc.Finish();
}

Result<std::vector<float>> DecodePpmFloats(ByteView payload, uint64_t offset, uint32_t n,
                                           int order) {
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

}  // namespace csrbf
