// spec §10.13: what coefficient mode 4's decoder (predicted_coder.cc) and
// encoder (encode/predicted_encoder.cc) share.
#ifndef CSRBF_CODEC_COEF_PREDICTED_MODE_H_
#define CSRBF_CODEC_COEF_PREDICTED_MODE_H_

#include <cstdint>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"

namespace csrbf {

// spec §10.13: the pair budget of a mode-4 stream, paid by the point count.
inline uint64_t PredictedModePairBudget(uint32_t n) {
  return kPredictedModePairsPerCoefficient * 2 * uint64_t{n};
}

// P[t] is in interleaved order (spec §10.1); lambda is in array order.
inline std::vector<float> ToArrayOrder(const std::vector<float>& interleaved, uint32_t n) {
  std::vector<float> lambda(interleaved.size());
  for (size_t t = 0; t < interleaved.size(); ++t) lambda[InterleavedIndex(t, n)] = interleaved[t];
  return lambda;
}

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_PREDICTED_MODE_H_
