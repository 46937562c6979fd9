// spec §10.3: the lossless PPM coefficient coder's symbolization and models,
// shared by its decoder (ppm_float_coder.cc) and encoder
// (encode/ppm_float_encoder.cc).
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
#ifndef CSRBF_CODEC_COEF_PPM_FLOAT_MODEL_H_
#define CSRBF_CODEC_COEF_PPM_FLOAT_MODEL_H_

#include <cstdint>
#include <vector>

#include "codec/entropy/binary_model.h"

namespace csrbf {

inline constexpr int kMantissaHighBits = 2;
inline constexpr int kMantissaLowBits = 23 - kMantissaHighBits;
inline constexpr uint32_t kHeadAlphabet = 512;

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
inline constexpr uint32_t kResidualAlphabet = 66;
inline constexpr int kResidualModelled = 3;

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
inline uint32_t Monotone(uint32_t u) { return (u & 0x80000000u) ? ~u : (u | 0x80000000u); }
inline uint32_t Unmonotone(uint32_t v) { return (v & 0x80000000u) ? (v ^ 0x80000000u) : ~v; }

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_PPM_FLOAT_MODEL_H_
