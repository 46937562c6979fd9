// The encoders of the COEF modes (spec §10), the mirror of the decoders in
// codec/coef/coef_internal.h. Internal to csrbf_coef_encode.
#ifndef CSRBF_CODEC_COEF_ENCODE_COEF_ENCODERS_H_
#define CSRBF_CODEC_COEF_ENCODE_COEF_ENCODERS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/coefficient_coder.h"
#include "csrbf/status.h"

namespace csrbf {

// spec §10.3: `iterations` < 0 = the default; the encoder keeps K = 0 (no
// prediction) when the geometry is incomplete or prediction does not pay.
Bytes EncodePpmFloats(std::span<const float> lambda, int order, const CoefficientGeometry& g,
                      int iterations = -1);

// spec §10.6.
Result<Bytes> EncodeShuffleZstd(std::span<const float> lambda);

// spec §10.7.
Bytes EncodeLossyUniform(std::span<const float> lambda, int bits, std::vector<float>* decoded);

// spec §10.8.
Bytes EncodeLossyAdaptive(std::span<const float> lambda, int bits, std::vector<float>* decoded);

// spec §10.13: `iterations` < 0 = kDefaultPredictedModeIterations. Fails with
// kInvalidArgument on incomplete geometry and kLimitExceeded when the pairs
// exceed the mode's budget; `decoded` (may be null) receives P[K] in array
// order, exactly what the decoder computes; `pairs` (may be null) the pairs.
Result<Bytes> EncodePredictedMode(uint32_t n, int iterations, const CoefficientGeometry& g,
                                  std::vector<float>* decoded, uint64_t* pairs);

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_ENCODE_COEF_ENCODERS_H_
