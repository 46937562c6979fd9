// Pieces the COEF coders share (spec §10). Internal to csrbf_coef.
#ifndef CSRBF_CODEC_COEF_COEF_INTERNAL_H_
#define CSRBF_CODEC_COEF_COEF_INTERNAL_H_

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/coefficient_coder.h"
#include "csrbf/status.h"

namespace csrbf {

inline uint32_t FloatBits(float f) { return std::bit_cast<uint32_t>(f); }
inline float BitsFloat(uint32_t u) { return std::bit_cast<float>(u); }

// spec §10.1: coding order interleaves each surface coefficient with its
// partner: lambda[0], lambda[N], lambda[1], lambda[N+1], ... Position t of
// that sequence is array index Interleaved(t, n); its class is t & 1.
inline size_t InterleavedIndex(size_t t, size_t n) { return (t >> 1) + (t & 1) * n; }

// spec §10.3: the order-k lossless PPM coder (payload = iteration count K,
// then range-coded bytes). `iterations` < 0 = the default; the encoder keeps
// K = 0 (no prediction) when the geometry is incomplete or prediction does
// not pay.
Bytes EncodePpmFloats(std::span<const float> lambda, int order, const CoefficientGeometry& g,
                      int iterations = -1);
Result<std::vector<float>> DecodePpmFloats(ByteView payload, uint64_t offset, uint32_t n,
                                           int order, const CoefficientGeometry& g);

// spec §10.6: byte-plane shuffle + zstd (payload = u32 length, zstd frame).
Result<Bytes> EncodeShuffleZstd(std::span<const float> lambda);
Result<std::vector<float>> DecodeShuffleZstd(ByteView payload, uint64_t offset, uint32_t n);

// spec §10.7: the paper's uniform B-bit quantizer.
Bytes EncodeLossyUniform(std::span<const float> lambda, int bits, std::vector<float>* decoded);
Result<std::vector<float>> DecodeLossyUniform(ByteView payload, uint64_t offset, uint32_t n,
                                              int bits);

// spec §10.8: power-of-two step, PPM-coded indices.
Bytes EncodeLossyAdaptive(std::span<const float> lambda, int bits, std::vector<float>* decoded);
Result<std::vector<float>> DecodeLossyAdaptive(ByteView payload, uint64_t offset, uint32_t n,
                                               int bits);

// spec §10.13: the prediction alone (payload = K, then zero padding).
// `iterations` < 0 = kDefaultPredictedModeIterations. The encoder fails with
// kInvalidArgument on incomplete geometry and kLimitExceeded when the pairs
// exceed the mode's budget; `decoded` (may be null) receives P[K] in array
// order, exactly what the decoder computes; `pairs` (may be null) the pairs.
Result<Bytes> EncodePredictedMode(uint32_t n, int iterations, const CoefficientGeometry& g,
                                  std::vector<float>* decoded, uint64_t* pairs);
Result<std::vector<float>> DecodePredictedMode(ByteView payload, uint64_t offset, uint32_t n,
                                               const CoefficientGeometry& g);

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_COEF_INTERNAL_H_
