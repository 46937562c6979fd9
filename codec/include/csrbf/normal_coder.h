// Normal quantization and the NORM stream (spec §9).
//
// Three schemes (header normal_scheme), all at `bits` = normal_bits (2..16):
// - kPaper: each component quantized to 2^bits levels, order-0 coded (§9.2);
// - kOctahedral: octahedral map, `bits` per octahedral coordinate (like
//   draco's -qn), order-0 coded (§9.3);
// - kPredicted (default): the normal is expressed in a frame around a
//   prediction from the nearest positions and already decoded normals, and
//   the residual cell (a stereographic grid around the prediction) is coded
//   with adaptive contexts (§9.4).
// Decoded normals are binary64 unit vectors produced by the exact operation
// sequence of §9.1; the encoder reports them so that the fit uses exactly what
// the decoder will see.
//
// Normals are coded in decoded point order (spec §5.1); `positions` are the
// decoded positions in that order, used by kPredicted to find neighbours.
// Thread-safety: pure functions.
#ifndef CSRBF_NORMAL_CODER_H_
#define CSRBF_NORMAL_CODER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Octahedral cell of a normal at `bits` per coordinate: s, t in [0, 2^bits - 2]
// (spec §9.1; odd number of levels so that the poles and the fold edges are
// exact).
struct OctCell {
  uint32_t s = 0, t = 0;
  friend bool operator==(const OctCell&, const OctCell&) = default;
};

// Nearest octahedral cell by angle among the rounded cell and its 8
// neighbours. `n` need not be unit length; a zero or non-finite n maps to +z.
OctCell OctahedralQuantize(const Vec3& n, int bits);
// spec §9.1: the decoded unit vector of an octahedral cell.
Vec3 OctahedralDequantize(const OctCell& c, int bits);
// Largest angle (radians) between a unit normal and the decoded normal of its
// quantized cell for kOctahedral: 3 * sqrt(2) / (2^bits - 2), a proven bound
// (spec §9.1); measured errors are far below it. kPredicted stays within the
// tighter PredictedErrorBound below.
double OctahedralErrorBound(int bits);

// kPredicted codes each normal as a cell of a residual grid of step 2 / M
// around its prediction (spec §9.4.3), M = PredictedGridSize(bits, fine):
// fine = 0 gives M = 2^bits - 2, the octahedral grid's step at its poles, and
// each fine step makes the grid 2^(1/8) finer (about 9% less angular error
// for about 0.25 bits more per normal), so that an encoder can meet an error
// target closely. 0 <= fine <= kMaxNormalFine; out-of-range values clamp.
inline constexpr int kMaxNormalFine = 7;
uint32_t PredictedGridSize(int bits, int fine);
// Largest angle (radians) between a unit normal and its kPredicted decoding:
// sqrt(2) / M (half the cell diagonal; the map of spec §9.4.3 never
// stretches), up to rounding. Measured maxima are close to it.
double PredictedErrorBound(int bits, int fine);

// Codes `normals` (one per position, any nonzero length) with scheme `s`;
// `fine` (kPredicted only, stored in the stream) as above.
// *decoded (may be null) receives exactly what DecodeNormals will return.
// Errors: kInvalidArgument for bits outside 2..16, fine outside 0..7 or
// nonzero for another scheme, size mismatch, or a non-finite position.
// Time O(N log N) for distinct positions; memory about 100 bytes per point.
Result<Bytes> EncodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                            std::span<const Vec3> normals, std::vector<Vec3>* decoded,
                            int fine = 0);

// Decodes positions.size() normals. kCorrupt / kTruncated with absolute
// offsets on bad input; the payload must be >= ceil(N/8) bytes (spec §3.4).
// kInvalidArgument for a non-finite position. Time O(N log N) for distinct
// positions (many coincident positions make kPredicted quadratic).
Result<std::vector<Vec3>> DecodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                                        ByteView payload, uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_NORMAL_CODER_H_
