// Normal quantization and the NORM stream (spec §9).
//
// Three schemes (header normal_scheme), all at `bits` = normal_bits (2..16):
// - kPaper: each component quantized to 2^bits levels, order-0 coded (§9.2);
// - kOctahedral: octahedral map, `bits` per octahedral coordinate (like
//   draco's -qn), order-0 coded (§9.3);
// - kPredicted (default): the normal is expressed in a frame around a
//   prediction from already decoded neighbours and the octahedral residual
//   from the frame's pole is coded with adaptive contexts (§9.4).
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
// quantized cell for kOctahedral and kPredicted: 3 * sqrt(2) / (2^bits - 2),
// a proven bound (spec §9.1); measured errors are far below it.
double OctahedralErrorBound(int bits);

// Codes `normals` (one per position, any nonzero length) with scheme `s`.
// *decoded (may be null) receives exactly what DecodeNormals will return.
// Errors: kInvalidArgument for bits outside 2..16 or size mismatch.
Result<Bytes> EncodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                            std::span<const Vec3> normals, std::vector<Vec3>* decoded);

// Decodes positions.size() normals. kCorrupt / kTruncated with absolute
// offsets on bad input; the payload must be >= ceil(N/8) bytes (spec §3.4).
Result<std::vector<Vec3>> DecodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                                        ByteView payload, uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_NORMAL_CODER_H_
