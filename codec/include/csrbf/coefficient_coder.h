// The COEF stream: the 2N CSRBF coefficients (spec §10).
//
// Coefficient array order (spec §10.1): lambda[0..N) belong to the surface
// centers in decoded point order, lambda[N..2N) to their off-surface partners
// (lambda[N + i] is the partner of lambda[i]). Both functions exchange this
// order; the stream interleaves internally.
//
// Modes (the header's coefficient_mode, spec §4 and §10.2):
//  - kLosslessPpm: order-k PPM over sign/exponent symbols, modelled top
//    mantissa bits, raw low mantissa bits (spec §10.3-§10.5). Bit-exact.
//  - kLosslessZstd: byte-plane shuffle then zstd (spec §10.6). Bit-exact, fast.
//  - kLossyUniform: the paper's lossy scheme, B-bit uniform quantization over
//    [min, max], adaptive binary coding of the indices (spec §10.7).
//  - kLossyAdaptive: quantization to a power-of-two step 2^s derived from B and
//    max |lambda|, indices coded with the PPM model of the lossless mode at a
//    fixed order (spec §10.8).
//
// Thread-safety: both functions are reentrant (no shared state). Memory: the
// PPM model is bounded by a fixed arena (spec §10.4, at most ~6 MB); the zstd
// mode allocates 8N bytes, which the payload minimum of spec §3.4 bounds by
// 64 x the payload size.
#ifndef CSRBF_COEFFICIENT_CODER_H_
#define CSRBF_COEFFICIENT_CODER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// The header fields that govern the COEF stream (spec §4.1).
struct CoefficientCoding {
  CoefficientMode mode = CoefficientMode::kLosslessPpm;
  int bits = 0;       // B: 2..24 in the lossy modes, 0 otherwise
  int ppm_order = 0;  // k: 0..8 in kLosslessPpm, 0 otherwise (kLossyAdaptive uses
                      // the fixed order of spec §10.8)
  friend bool operator==(const CoefficientCoding&, const CoefficientCoding&) = default;
};

// The library default, chosen by measurement (README, "Coefficients").
CoefficientCoding DefaultCoefficientCoding();

// kOk, or kInvalidArgument (encoder side) / kCorrupt (decoder side, from a
// header) naming the field when mode, bits or ppm_order are out of range for
// the mode (spec §10.2).
Status ValidateCoefficientCoding(const CoefficientCoding& c, ErrorCode code = ErrorCode::kInvalidArgument);

// Encoder helper for kLossyAdaptive (spec §10.8): the smallest B in 2..24
// whose step 2^s gives every coefficient an error of at most `max_error`
// (the bound is 2^(s-1)); 24 when even B = 24 is coarser, 2 when lambda is
// empty or all zero. NaN/Inf entries are ignored here (the encoder rejects
// them). Lets a caller choose the quantization from a target error.
int AdaptiveBitsForMaxError(std::span<const float> lambda, double max_error);

// Encodes lambda (2N entries, N = lambda.size() / 2) into a COEF payload.
// `positions` (decoded surface positions in point order) is not used by
// format 1.0 and may be empty. If `decoded` is not null it receives exactly
// what DecodeCoefficients will return: lambda bit for bit in the lossless
// modes, the dequantized values in the lossy modes.
// Errors: kInvalidArgument for an odd size, N > kSpecMaxPoints, an invalid
// `c`, or a NaN/Inf coefficient (the message names its index).
// The returned payload is already padded with zeros to the spec §3.4 minimum
// of ceil(N/8) bytes; the decoder accepts any further zero padding.
Result<Bytes> EncodeCoefficients(const CoefficientCoding& c, std::span<const float> lambda,
                                 std::span<const Vec3> positions, std::vector<float>* decoded);

// Decodes a COEF payload into 2N coefficients. `payload` is the whole chunk
// payload (coded bytes followed by zero padding); `payload_offset` is its
// absolute offset in the file, used in error positions. `positions` as above.
// Errors: kCorrupt (an invalid `c`, a payload shorter than ceil(N/8) bytes
// (spec §3.4), an impossible symbol or parameter, nonzero padding),
// kTruncated (the coded data ends early), kLimitExceeded (N > kSpecMaxPoints).
// Never reads outside `payload`; every allocation is bounded by N, which the
// spec §3.4 minimum ties to the payload size.
Result<std::vector<float>> DecodeCoefficients(const CoefficientCoding& c, uint32_t point_count,
                                              std::span<const Vec3> positions, ByteView payload,
                                              uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_COEFFICIENT_CODER_H_
