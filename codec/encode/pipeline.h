// The stages of the encoder, shared by Encode and EncodeToTarget:
//  1. PrepareSelection: MPU curvature of the full input, once (paper §4,
//     "Curvature Estimation"), in normalized coordinates;
//  2. SelectPoints: prioritized subsampling (eq. 9) to a target;
//  3. EncodeKept: quantize, code geometry, fit on the decoded geometry, code
//     coefficients, measure.
#ifndef CSRBF_CODEC_ENCODE_PIPELINE_H_
#define CSRBF_CODEC_ENCODE_PIPELINE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/encoder.h"
#include "csrbf/normalize.h"

namespace csrbf::encode_internal {

Status ValidateEncodeInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           const EncodeOptions& opt);

// What subsampling needs of the input, computed once per input.
struct Selection {
  NormalizeTransform transform;   // model units -> bbox diagonal 1
  std::vector<Vec3> normalized;   // the input points, normalized
  std::vector<double> max_curvature;  // max(|k1|, |k2|) per point, normalized units
};
Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep);

// The kept input indices (ascending) for the options' target (target_points,
// target_ratio or min_density), or for `target_points` when it is > 0.
// Fills the report's subsampling fields.
Result<std::vector<uint32_t>> SelectPoints(const Selection& s, const EncodeOptions& opt,
                                           uint32_t target_points, EncodeReport* rep);

// Encodes the input points listed in `kept` (indices into positions).
Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_PIPELINE_H_
