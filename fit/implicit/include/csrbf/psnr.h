// Reconstruction quality of an implicit (paper §3.2, eq. 5 and 6).
//
//   PSNR [dB] = 20 log10(peak / d),   d = mean over points of |f(p)| / |grad f(p)|
//
// peak is the bounding-box diagonal of the ORIGINAL model and the points are
// the original points (not the subset). One function serves the encoder's
// report, the tools and the benchmarks, so the figures they print agree.
//
// How awkward points enter the figures (never dropped silently):
//  - A hole is an original point with no center within sigma: f = 0 and
//    grad f = 0 there, so the Taubin distance is 0/0. Holes are EXCLUDED from
//    `mean_taubin` / `psnr_db` (the paper's figure cannot say anything about
//    them) and COUNTED in `holes`. `mean_with_penalty` / `psnr_with_penalty_db`
//    include them with the distance to the nearest center as their error, a
//    figure that holes cannot flatter.
//  - A point with centers in range but |grad f| == 0 (or a non-finite
//    distance) is excluded the same way, counted in `skipped_zero_gradient`,
//    and enters the penalty mean with its nearest-center distance as well.
//  - `psnr_between_centers_db` is the same mean restricted to original points
//    that are not themselves centers (is_center[i] == 0): a subset
//    interpolates its own points, so the paper's figure collects free zeros
//    there; this figure shows what the surface does between centers.
// A mean over zero points is reported as NaN (and its PSNR as NaN); a mean of
// exactly 0 gives +infinity dB.
#ifndef CSRBF_PSNR_H_
#define CSRBF_PSNR_H_

#include <cstddef>
#include <cstdint>
#include <span>

#include "csrbf/implicit.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

struct QualityReport {
  double psnr_db = 0;                   // the paper's eq. 5 over `evaluated` points
  double psnr_between_centers_db = 0;   // over evaluated points with is_center == 0
  double psnr_with_penalty_db = 0;      // all points; holes etc. at nearest-center distance
  double mean_taubin = 0;               // d of eq. 6 over `evaluated` points
  double mean_taubin_between_centers = 0;
  double mean_with_penalty = 0;
  double max_taubin = 0;                // largest single Taubin distance evaluated
  double peak = 0;
  size_t points = 0;                    // original points given
  size_t evaluated = 0;                 // points in mean_taubin
  size_t evaluated_between_centers = 0; // points in mean_taubin_between_centers
  size_t holes = 0;                     // no center within sigma
  size_t skipped_zero_gradient = 0;     // centers in range but |grad f| == 0
  uint64_t center_tests = 0;            // the work spent (Implicit's center tests and visits)
  // OK, or kLimitExceeded when max_center_tests stopped the measurement
  // (every figure is then NaN).
  Status status;
};

// 20 log10(peak / d); +inf for d == 0, NaN when d is NaN.
double PsnrFromDistance(double peak, double mean_distance);

// `is_center` is empty or has one entry per original point (nonzero = that
// original point is one of the surface centers). `threads` as in
// Implicit::EvaluateMany. Sizes that differ make is_center ignored and every
// figure NaN with points = original_points.size() (a caller bug, not data).
// `max_center_tests` > 0 bounds the work of the evaluations and of the
// nearest-center searches for holes together (a file's sigma sets the cost
// per point: up to all its centers, Implicit); past it `status` is
// kLimitExceeded.
QualityReport MeasureQuality(const Implicit& f, std::span<const Vec3> original_points,
                             double peak, std::span<const uint8_t> is_center = {},
                             int threads = 1, uint64_t max_center_tests = 0);

// Bounding-box diagonal of a point set (0 for fewer than 2 points).
double BoundingBoxDiagonal(std::span<const Vec3> points);

}  // namespace csrbf

#endif  // CSRBF_PSNR_H_
