// The stages of the encoder, shared by Encode and EncodeToTarget:
//  0. ScreenInput: gross outliers out, inverted normals flipped
//     (outliers.h, orientation.h);
//  1. PrepareSelection: MPU curvature of the input (or of a uniform subset
//     of a large one), once (paper §4, "Curvature Estimation"), in
//     normalized coordinates;
//  2. SelectPoints: prioritized subsampling (eq. 9) to a target;
//  3. EncodeKept: (with a Selection) move the kept points onto its MPU
//     surface, quantize, code geometry, fit on the decoded geometry, code
//     coefficients, measure.
#ifndef CSRBF_CODEC_ENCODE_PIPELINE_H_
#define CSRBF_CODEC_ENCODE_PIPELINE_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "csrbf/curvature.h"
#include "csrbf/encoder.h"
#include "csrbf/normalize.h"
#include "csrbf/subsample.h"

namespace csrbf::encode_internal {

using Clock = std::chrono::steady_clock;
inline double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
inline Vec3 Unit(const Vec3& n) { return (1.0 / Norm(n)) * n; }

// Where each stage starts, as the fraction of the whole encode that
// EncodeOptions::progress reports (rough shares of a large encode).
inline constexpr double kProgressScreening = 0.0;
inline constexpr double kProgressCurvature = 0.02;
inline constexpr double kProgressSubsampling = 0.3;
inline constexpr double kProgressGeometry = 0.5;
inline constexpr double kProgressFit = 0.6;
inline constexpr double kProgressCoefficients = 0.85;
inline constexpr double kProgressQuality = 0.9;

Status ValidateEncodeInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           const EncodeOptions& opt);

// The input as the encoder uses it. Views the caller's arrays unless
// screening changed something, then its own copies (so it is move-only:
// the views point into it).
struct ScreenedInput {
  std::span<const Vec3> positions, normals;
  std::vector<Vec3> owned_positions, owned_normals;
  // The PSNR peak: bounding-box diagonal of the points that are not gross
  // outliers (whether or not they were removed).
  double psnr_peak = 0;

  ScreenedInput() = default;
  ScreenedInput(ScreenedInput&&) = default;
  ScreenedInput& operator=(ScreenedInput&&) = default;
  ScreenedInput(const ScreenedInput&) = delete;
  ScreenedInput& operator=(const ScreenedInput&) = delete;
};
// Finds gross outliers and checks the normals' orientation; removes and
// flips as opt.remove_outliers / fix_inverted_normals say, and fills the
// report's screening fields. The input must have passed ValidateEncodeInput.
ScreenedInput ScreenInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                          const EncodeOptions& opt, EncodeReport* rep);

// What subsampling needs of the input, computed once per input.
struct Selection {
  NormalizeTransform transform;   // model units -> bbox diagonal 1
  std::vector<Vec3> normalized;   // the input points, normalized
  std::vector<double> max_curvature;  // max(|k1|, |k2|) per point, normalized units
  // The MPU implicit of the whole input (normalized coordinates) that the
  // curvatures came from; EncodeKept projects the kept points onto it
  // (EncodeOptions::smooth_centers). Null: no smoothing.
  std::shared_ptr<const MpuImplicit> surface = nullptr;
  // Input indices of `normalized` when the selection runs on a subset of
  // the input (EncodeOptions::selection_points); empty: all of it.
  std::vector<uint32_t> subset = {};
  size_t input_size = 0;  // the input's size (with a subset)
  // What SelectPoints' subsampling runs on `normalized` share (the
  // candidate density exponents, EncodeToTarget's probes); null = none
  // (Encode drops it after its last subsampling, so that its memory is
  // not held through the fits).
  std::shared_ptr<SubsampleCache> subsample_cache = std::make_shared<SubsampleCache>();
};

// EncodeOptions::density_exponent, automatic: the candidates, the paper's
// cost first (it wins ties).
inline constexpr double kCandidateDensityExponents[] = {0.0, 0.5};

// EncodeOptions::selection_points, automatic: at least this many points...
inline constexpr uint64_t kSelectionMinPoints = 200000;
// ... and this many times the count asked for.
inline constexpr uint64_t kSelectionOversampling = 16;
// With `selection_points` (> 0) below the input size, on that many input
// points: a uniform random subset, the same for the same input size
// (UniformSubset). Reports progress as the "curvature" stage.
Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep,
                                   uint32_t selection_points = 0);

// `count` of the indices 0..n-1, ascending, chosen uniformly at random by
// selection sampling (Knuth's Algorithm S) from a fixed-seed generator: the
// same on every machine.
std::vector<uint32_t> UniformSubset(size_t n, size_t count);

// How many input points the selection stages see for a count of `target`
// points (0: no count, min_density): EncodeOptions::selection_points.
uint32_t SelectionSize(const EncodeOptions& opt, size_t input_points, uint64_t target);

// The kept input indices (ascending) for the options' target (target_points,
// target_ratio or min_density), or for `target_points` when it is > 0;
// indices into the input (through s.subset). Fills the report's
// subsampling fields.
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

// EncodeOptions::fit for `kept` of `input_points` kept: kAutomatic resolved
// (least squares unless the coefficients are predicted or every input
// point is kept), the others as given.
FitMethod ResolvedFit(const EncodeOptions& opt, size_t kept, size_t input_points);
// EncodeOptions::coefficients for the fit made (kCoefficientBitsByFit
// resolved, the others as given).
CoefficientCoding CodingFor(const EncodeOptions& opt, FitMethod resolved_fit);

// Encodes the input points listed in `kept` (indices into positions). With
// `selection` (its surface set), opt.smooth_centers / smooth_normals and at
// most opt.smooth_max_kept_fraction of the input kept, the centers are the
// kept points projected onto the selection's surface (SmoothKept); quality is
// still measured against `positions`, the kept ones counting as centers,
// with `psnr_peak` as the peak (0: the bounding-box diagonal of positions).
Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep, const Selection* selection = nullptr,
                         double psnr_peak = 0);

// With opt.measure_quality and opt.measure_exact_error: decodes `file` and
// fills rep->exact (exact_error.h) against the screened input `in` with its
// PSNR peak, or rep->exact_error_status with the reason it could not, and
// rep->t_exact. opt.input_triangles index the original input, so they are
// the reverse reference only when screening removed no point
// (in.positions.size() == input_points); otherwise the points and normals are.
void MeasureExactQuality(const Bytes& file, const ScreenedInput& in, size_t input_points,
                         const EncodeOptions& opt, EncodeReport* rep);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_PIPELINE_H_
