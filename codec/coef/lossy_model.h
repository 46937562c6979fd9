// spec §10.7 and §10.8: what the two lossy modes' decoder (lossy_coder.cc)
// and encoder (encode/lossy_encoder.cc) share: the model sizes and the
// uniform dequantizer, in binary64 with no fused operations.
#ifndef CSRBF_CODEC_COEF_LOSSY_MODEL_H_
#define CSRBF_CODEC_COEF_LOSSY_MODEL_H_

#include <cstdint>

namespace csrbf {

// spec §10.7: the top kUniformModelBits bits of each index are modelled (a
// bit tree per class); the rest are raw. 10 bits keep the model at 2 x 1024
// binary models, enough to learn the coefficient histogram at every B.
inline constexpr int kUniformModelBits = 10;

// spec §10.8.
inline constexpr int kAdaptiveOrder = 2;
inline constexpr int kAdaptiveHighBits = 4;
inline constexpr uint32_t kAdaptiveAlphabet = 64;  // sign << 5 | bit length (0..24)

inline double UniformStep(float lo, float hi, int bits) {
  return (double(hi) - double(lo)) / double((uint32_t{1} << bits) - 1);
}

inline float UniformDequant(float lo, double step, uint32_t q) {
  return float(double(lo) + double(q) * step);
}

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_LOSSY_MODEL_H_
