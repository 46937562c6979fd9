// The COEF stream: the 2N CSRBF coefficients (spec §10).
//
// Coefficient array order (spec §10.1): lambda[0..N) belong to the surface
// centers in decoded point order, lambda[N..2N) to their off-surface partners
// (lambda[N + i] is the partner of lambda[i]). Both functions exchange this
// order; the stream interleaves internally.
//
// Modes (the header's coefficient_mode, spec §4 and §10.2):
//  - kLosslessPpm: each value predicted by a few iterations of a decoder-side
//    solve (spec §10.12), the residual of its monotone integer image coded
//    with an order-k PPM model of its bit length and sign plus modelled and
//    raw bits (spec §10.3-§10.5); without geometry, order-k PPM over
//    sign/exponent symbols, modelled top mantissa bits, raw low bits. Bit-exact.
//  - kLosslessZstd: byte-plane shuffle then zstd (spec §10.6). Bit-exact, fast.
//  - kLossyUniform: the paper's lossy scheme, B-bit uniform quantization over
//    [min, max], adaptive binary coding of the indices (spec §10.7).
//  - kLossyAdaptive: quantization to a power-of-two step 2^s derived from B and
//    max |lambda|, indices coded with the PPM model of the lossless mode at a
//    fixed order (spec §10.8).
//  - kPredicted: no coefficients are stored; the payload names an iteration
//    count K and both sides take lambda = the K-iteration prediction of spec
//    §10.12 (spec §10.13). The file's function is then the prediction, not
//    the fit: the encoder measures its quality on exactly that.
//
// Thread-safety: both functions are reentrant (no shared state). Memory: the
// PPM model is bounded by a fixed arena (spec §10.4, at most ~6 MB); the
// prediction by 48 neighbour pairs (12 bytes each) per payload byte plus
// ~220 bytes per coefficient, at most 4 coefficients per byte (spec
// §10.12.4); the zstd
// mode allocates 8N bytes, which the payload minimum of spec §3.4 bounds by
// 64 x the payload size.
#ifndef CSRBF_COEFFICIENT_CODER_H_
#define CSRBF_COEFFICIENT_CODER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/coding_options.h"
#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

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

// What a COEF coder may use of the reconstruction (spec §10.12: the lossless
// mode predicts lambda by a few iterations of a decoder-side solve of
// Phi lambda = d): the centers and targets of spec §5.3 as BuildCenters and
// BuildTargets return them (csrbf/offsurface.h), built once from the decoded
// geometry, and the header's kernel and sigma. The spans must outlive the
// call. An empty geometry makes the lossless mode code without prediction
// (iteration count 0, spec §10.3), which is also what the per-coder stream
// vectors use.
struct CoefficientGeometry {
  CoefficientGeometry() = default;
  CoefficientGeometry(std::span<const Vec3> c, std::span<const double> d, Kernel k, double s)
      : centers(c), targets(d), kernel(k), sigma(s) {}
  // True when prediction is possible: 2N centers and targets, finite
  // sigma > 0 and a defined kernel.
  bool complete(size_t point_count) const;

  std::span<const Vec3> centers;   // 2N: [0, N) surface points, [N, 2N) partners
  std::span<const double> targets;  // 2N: 0 for the surface, +s_i for partner N + i
  Kernel kernel = Kernel::kC2;
  double sigma = 0;  // header sigma
};

// Encodes lambda (2N entries, N = lambda.size() / 2) into a COEF payload.
// `geometry` is what the decoder will know before COEF (the centers and
// targets it builds, and header fields); with complete geometry the
// lossless PPM mode predicts each value and codes the residual (spec §10.3),
// choosing the iteration count that gives the smaller payload (0, no
// prediction, included). Other modes ignore it. If `decoded` is not null it receives exactly
// what DecodeCoefficients will return: lambda bit for bit in the lossless
// modes, the dequantized values in the lossy modes.
// kPredicted ignores lambda's values (only its size counts) and needs
// complete geometry (kInvalidArgument otherwise); it fails with
// kLimitExceeded when the geometry has more neighbour pairs than the mode
// allows (spec §10.13: a support too wide for the point spacing), and the
// caller then chooses another mode. `prediction_pairs` (may be null)
// receives the pairs of a kPredicted prediction.
// Errors: kInvalidArgument for an odd size, N > kSpecMaxPoints, an invalid
// `c`, or a NaN/Inf coefficient (the message names its index).
// The returned payload is already padded with zeros to the spec §3.4 minimum
// of ceil(N/8) bytes; the decoder accepts any further zero padding.
Result<Bytes> EncodeCoefficients(const CoefficientCoding& c, std::span<const float> lambda,
                                 const CoefficientGeometry& geometry, std::vector<float>* decoded,
                                 uint64_t* prediction_pairs = nullptr);

// Decodes a COEF payload into 2N coefficients. `payload` is the whole chunk
// payload (coded bytes followed by zero padding); `payload_offset` is its
// absolute offset in the file, used in error positions. `geometry` must be
// the encoder's (a predicted stream without complete geometry is kCorrupt).
// Errors: kCorrupt (an invalid `c`, a payload shorter than ceil(N/8) bytes
// (spec §3.4), an impossible symbol or parameter, nonzero padding, a
// prediction the geometry cannot support), kLimitExceeded (the prediction's
// neighbour pairs above the budget of spec §10.12.4),
// kTruncated (the coded data ends early), kLimitExceeded (N > kSpecMaxPoints;
// in kPredicted more than 96 neighbour pairs per coefficient, spec §10.13).
// Never reads outside `payload`; every allocation is bounded by N, which the
// spec §3.4 minimum ties to the payload size.
Result<std::vector<float>> DecodeCoefficients(const CoefficientCoding& c, uint32_t point_count,
                                              const CoefficientGeometry& geometry, ByteView payload,
                                              uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_COEFFICIENT_CODER_H_
