// The stages of the encoder, shared by Encode and EncodeToTarget:
//  1. PrepareSelection: MPU curvature of the full input, once (paper §4,
//     "Curvature Estimation"), in normalized coordinates;
//  2. SelectPoints: prioritized subsampling (eq. 9) to a target;
//  3. EncodeKept: (with a Selection) move the kept points onto its MPU
//     surface, quantize, code geometry, fit on the decoded geometry, code
//     coefficients, measure.
#ifndef CSRBF_CODEC_ENCODE_PIPELINE_H_
#define CSRBF_CODEC_ENCODE_PIPELINE_H_

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "csrbf/curvature.h"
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
  // The MPU implicit of the whole input (normalized coordinates) that the
  // curvatures came from; EncodeKept projects the kept points onto it
  // (EncodeOptions::smooth_centers). Null: no smoothing.
  std::shared_ptr<const MpuImplicit> surface = nullptr;
};
Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep);

// The kept input indices (ascending) for the options' target (target_points,
// target_ratio or min_density), or for `target_points` when it is > 0.
// Fills the report's subsampling fields.
Result<std::vector<uint32_t>> SelectPoints(const Selection& s, const EncodeOptions& opt,
                                           uint32_t target_points, EncodeReport* rep);

// The kept points moved onto the MPU zero set (model units, one per kept
// index): up to two Newton steps x -= f grad f / |grad f|^2 in normalized
// coordinates; normals = grad f / |grad f|. A point whose step would exceed
// `max_move` (normalized units), or where f is undefined, keeps its input
// position and normal. `moved` counts the points that moved.
struct KeptGeometry {
  std::vector<Vec3> positions, normals;
  uint32_t moved = 0;
};
KeptGeometry SmoothKept(const MpuImplicit& surface, const NormalizeTransform& transform,
                        std::span<const Vec3> positions, std::span<const Vec3> normals,
                        std::span<const uint32_t> kept, double max_move, bool positions_too,
                        bool normals_too);

// Encodes the input points listed in `kept` (indices into positions). With
// `selection` (its surface set), opt.smooth_centers / smooth_normals and at
// most opt.smooth_max_kept_fraction of the input kept, the centers are the
// kept points projected onto the selection's surface (SmoothKept); quality is
// still measured against `positions`, the kept ones counting as centers.
Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep, const Selection* selection = nullptr);

// With opt.measure_quality and opt.measure_exact_error: decodes `file` and
// fills rep->exact (exact_error.h) against the input, or
// rep->exact_error_status with the reason it could not, and rep->t_exact.
void MeasureExactQuality(const Bytes& file, std::span<const Vec3> positions,
                         std::span<const Vec3> normals, const EncodeOptions& opt,
                         EncodeReport* rep);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_PIPELINE_H_
