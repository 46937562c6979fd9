// Pieces the COEF coders share (spec §10), and the decoders of the modes.
// Internal to csrbf_coef and csrbf_coef_encode.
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

// The decoders of the COEF modes; their encoders are in
// codec/coef/encode/coef_encoders.h.

// spec §10.3: the order-k lossless PPM coder (payload = iteration count K,
// then range-coded bytes).
Result<std::vector<float>> DecodePpmFloats(ByteView payload, uint64_t offset, uint32_t n,
                                           int order, const CoefficientGeometry& g);

// spec §10.6: byte-plane shuffle + zstd (payload = u32 length, zstd frame).
Result<std::vector<float>> DecodeShuffleZstd(ByteView payload, uint64_t offset, uint32_t n);

// spec §10.7: the paper's uniform B-bit quantizer.
Result<std::vector<float>> DecodeLossyUniform(ByteView payload, uint64_t offset, uint32_t n,
                                              int bits);

// spec §10.8: power-of-two step, PPM-coded indices.
Result<std::vector<float>> DecodeLossyAdaptive(ByteView payload, uint64_t offset, uint32_t n,
                                               int bits);

// spec §10.13: the prediction alone (payload = K, then zero padding).
Result<std::vector<float>> DecodePredictedMode(ByteView payload, uint64_t offset, uint32_t n,
                                               const CoefficientGeometry& g);

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_COEF_INTERNAL_H_
