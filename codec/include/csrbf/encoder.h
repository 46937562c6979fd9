// Encoding a point set (positions + unit normals) into a .csrbf file: the
// whole pipeline of Kitago & Gopi 2006 with this library's coders.
//
//   curvature (MPU, once, on the full input)         fit/curvature
//   prioritized subsampling (eq. 9)                   fit/subsample
//   kept points moved onto the MPU surface (denoise)  codec/encode (smooth_centers)
//   quantization, duplicate merge, set coding         codec/geom   spec §8
//   normal coding                                     codec/geom   spec §9
//   off-surface centers on the DECODED geometry       fit/solve    spec §5.3, §7
//   CSRBF fit (sparse SPD solve)                      fit/solve
//   coefficient coding                                codec/coef   spec §10
//
// The fit runs on exactly what the decoder will rebuild, so the decoded
// function is the encoder's function, and the reported PSNR is the PSNR of the
// file as written (dequantized coefficients included).
//
// Thread-safety: Encode is reentrant; it shares no state between calls.
#ifndef CSRBF_ENCODER_H_
#define CSRBF_ENCODER_H_

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/coding_options.h"
#include "csrbf/exact_error.h"
#include "csrbf/header.h"
#include "csrbf/least_squares_options.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

enum class FitMethod : uint8_t {
  kInterpolate = 0,   // Phi lambda = d at the centers (paper eq. 2-4)
  kLeastSquares = 1,  // and least squares over every input point
  kAutomatic = 2,     // kLeastSquares where it applies, else kInterpolate (EncodeOptions::fit)
};
// "interpolate", "least-squares", "automatic"
std::string_view FitMethodName(FitMethod m);

struct EncodeOptions {
  // --- How many points to keep (the first that applies wins) ---
  uint32_t target_points = 0;  // keep this many (0 = not set)
  double target_ratio = 0;     // keep this fraction of the input (0 = not set)
  bool min_density = false;    // subsample until the paper's minimal density
  // With none set: keep min(n, default_points) points, so that the fit's
  // time and memory stay bounded on any input (0 = keep every point, the
  // former default: 1.5M points ran past 9 minutes at 5.8 GB). 50,000 by
  // measurement (README "Default point count", BENCHMARKS.md "Encoder
  // defaults"): every shared model but igea keeps all its points; igea
  // (134k) keeps 50k at 86.6 dB in 273 KB (all of it: 89.8 dB, 681 KB, 2.2x
  // the memory), and a 2M-point input 50k in 24 s of CPU and 391 MB.
  uint32_t default_points = 50000;

  // --- Input screening (the report says what was found and done) ---
  // Gross outliers (codec/encode/outliers.h: points outside robust fences
  // and not connected to the data) are left out of everything: bounding
  // box, grid, fit and PSNR. Kept (false), they are encoded as given and
  // the report warns; the PSNR peak is the inliers' diagonal either way.
  bool remove_outliers = true;
  // Normals that clearly point inward (codec/encode/orientation.h: the
  // extreme points' normals face the inside) are flipped before encoding,
  // so that the function is positive outside. false: encoded as given (the
  // report still says they look inverted).
  bool fix_inverted_normals = true;

  // --- Large inputs ---
  // Curvature and subsampling see at most this many input points, a
  // deterministic uniform random subset when the input is larger: the kept
  // points are chosen among them (and smoothed onto their MPU surface); the
  // PSNR is still measured against every input point. 0 = automatic:
  // max(200,000, 16 x the count asked for), the whole input for
  // min_density. On every point of a 2M-point input the MPU fit took 64 s
  // CPU and subsampling 11 s, while a count far below the input needs only
  // a denser set to choose from (README "Large inputs", with the PSNR
  // measured with and without it).
  uint32_t selection_points = 0;

  // --- Subsampling (paper eq. 9); lengths are relative to the model ---
  double alpha = 0;               // subsampling support factor; 0 = chosen from the target
                                  // by the subsampler (fit/include/csrbf/subsample.h)
  double epsilon_relative = -1;   // curvature weight; < 0 = the library default
  // The kept density follows the input's own sampling density to this
  // power (SubsampleOptions::density_exponent): 0 = the paper's cost of
  // eq. 9 (kept points spread evenly), 0.5 = denser where the input is
  // denser (an adaptive mesh put its vertices where the detail is).
  // < 0 (the default) = automatic: Encode selects and encodes with each of
  // 0 and 0.5 and keeps the file with the higher PSNR (eq. 5; measured
  // even when measure_quality is off), ties to the paper's. Why both: on
  // the measured models neither exponent wins everywhere (BENCHMARKS.md,
  // "Subsampling adaptive input": 0.5 gains 1 to 5 dB on spot, cow,
  // teapot and the generated adaptive blob at 2k/5k, and loses 0.5 to 8 dB
  // on bunny, igea, alligator and the blob at 10k), and with the better of
  // the two we are ahead of a uniform random subset on every one of them.
  // It costs one more subsampling, fit and coefficient coding (the
  // curvature is computed once). EncodeToTarget's probes use the paper's
  // cost (0) when automatic.
  double density_exponent = -1;

  // --- Denoising the kept points (encoder only; the file is unchanged in kind) ---
  // smooth_centers: move each kept point onto the MPU implicit fitted to ALL
  // input points (those the selection saw: selection_points; the curvature
  // stage's; two Newton steps along its gradient,
  // a point that would move more than 1% of the bounding-box diagonal stays
  // put); smooth_normals: take the kept point's normal from that implicit's
  // gradient. Then quantize as usual: the file stores ordinary centers and the
  // decoder is unchanged. Why: a subset of a noisy scan interpolates the noise
  // exactly and is bumpy between its points; the MPU's local quadrics average
  // it (as quadric decimation's least-squares vertices do). Applies when the
  // encoder subsamples (Encode with a target, EncodeToTarget); with every
  // point kept there is no MPU fit and nothing is moved.
  // Measured on the bunny (csrbf-bench --only subsamplers, beta 1.5, V12 N8),
  // PSNR all points / between centers [dB], off -> on:
  //   2,000:  64.83 / 64.36 -> 65.32 / 64.93
  //   5,000:  72.07 / 70.94 -> 72.70 / 72.01
  //   10,000: 77.26 / 75.05 -> 77.15 / 76.51
  //   12,581: 78.68 / 75.87 -> 78.01 / 77.45
  //   17,974: 81.48 / 77.41 -> 79.21 / 79.00
  // (positions alone give nearly all of it, normals alone +0.04 dB; beta 2.0
  // and 2.5 change ours by < 0.1 dB, so beta stays 1.5). Dense subsets lose
  // on the all-points figure (half the input are centers at 17,974, and
  // unsmoothed they score exactly zero), so smoothing applies only while the
  // kept points are at most smooth_max_kept_fraction of the input: 0.3 lies
  // between the measured win at 0.28 (10,000) and loss at 0.35 (12,581).
  bool smooth_centers = true;
  bool smooth_normals = true;
  double smooth_max_kept_fraction = 0.3;

  // --- Reconstruction ---
  Kernel kernel = Kernel::kC2;
  double beta = 1.5;              // sigma = beta * RecommendedSupportSize(kept points)
  // How lambda is fitted to the centers (csrbf_fit.h). kInterpolate: the
  // paper's Phi lambda = d, f exactly 0 at every kept point. kLeastSquares:
  // then least squares over every input point too (SolveCsrbfLeastSquares
  // with `least_squares`, from the interpolating solution), so the surface
  // follows all of the input rather than the kept points alone; f is then
  // only near 0 at the kept points. The file is an ordinary one (modes 0-3
  // store lambda); kPredicted, whose decoder computes the interpolating
  // lambda itself, refuses it (kInvalidArgument). kAutomatic:
  // kLeastSquares, except kInterpolate with kPredicted coefficients or when
  // every input point is kept (the data rows would be the centers again);
  // the report says which was used. kAutomatic is the default, with 4
  // normal bits and B = 14 for the least-squares coefficients (16 where it
  // interpolates, `coefficients` below): BENCHMARKS.md "Defaults: least
  // squares, 14-bit coefficients, 4-bit normals" measures it against the
  // former interpolating defaults on every corpus model, and "Least-squares
  // coefficients" the fit itself: with the default
  // least_squares.center_weight the exact reverse error stays within 0.4 dB
  // of the interpolating fit's or better while the forward error improves
  // by 1.1-3.7 dB; center_weight 1 invents surface (igea at 2,000 points:
  // reverse error 10 dB worse). With the automatic density exponent
  // the candidates are compared on the interpolating fit and the winner
  // alone is fitted by least squares. At most least_squares_max_points
  // input points take part (a fixed uniform random subset above that, as
  // for selection_points), which bounds its time and memory; 50,000 by
  // measurement (igea at 5,000 points: all 134k input points gain 0.5 dB
  // more for 4x the fit time). Memory: about 24 bytes per (input point,
  // center within sigma) pair (csrbf_fit.h), about 100 MB for the bunny
  // kept to 5,000 points (36k rows, 4.0M pairs). Measured in BENCHMARKS.md,
  // "Least-squares coefficients".
  FitMethod fit = FitMethod::kAutomatic;
  LeastSquaresOptions least_squares;
  uint32_t least_squares_max_points = 50000;

  // --- Coding ---
  PositionScheme position_scheme = PositionScheme::kSet;
  int position_bits = 12;
  NormalScheme normal_scheme = NormalScheme::kPredicted;
  // 4: the normals only orient the off-surface points (spec §5.3); 4 bits
  // instead of 8 save 12% of the file for at most 0.22 dB (BENCHMARKS.md
  // "Normal bits with the interpolating default").
  int normal_bits = 4;
  // kPredicted falls back to kPredictedModeFallback when the support has
  // more neighbour pairs than the mode allows (spec §10.13; a beta far above
  // the default); EncodeReport::coefficients says what was written.
  // By default lossy-adaptive with B by the fit (kCoefficientBitsByFit:
  // 14 for least squares, 16 for interpolation).
  CoefficientCoding coefficients = kDefaultEncoderCoefficients;
  // EncodeToTarget only: also try one position bit and two normal bits less
  // than the above, and keep whichever meets the goal best.
  bool search_bit_depths = true;

  // --- Reporting ---
  bool measure_quality = true;    // PSNR of the decoded function against the input
  // Also the exact two-sided error of the file as written (exact_error.h):
  // decodes it, extracts its mesh and measures both directions with
  // `exact_error` (by default at most 100,000 input points, a stated
  // subset above that). Off by default: it costs about as much as the
  // encode itself on small inputs (csrbf-enc turns it on).
  bool measure_exact_error = false;
  ExactErrorOptions exact_error;
  // The input's triangles (indices into positions), for the reverse
  // direction against the input mesh; empty: against the points and their
  // normals. Not owned: must outlive the call.
  std::span<const std::array<uint32_t, 3>> input_triangles;
  std::string meta;               // extra `meta` chunk text (key=value lines)
  // Called with a stage's name and the fraction of the whole encode done so
  // far (0..1, non-decreasing): at the start of each stage, in the order
  // "screening", "curvature", "subsampling", "geometry", "fit",
  // "coefficients", "quality", "done" (the selection stages only when the
  // encoder subsamples, quality only with measure_quality), and during the
  // long ones (curvature, subsampling: about every 1% of their work) with
  // the same name again. May be empty. Called from the encoding thread.
  std::function<void(const char* stage, double fraction)> progress;
};

// What Encode did, for --json and reports. Keys match spec'd JSON names.
struct EncodeReport {
  uint32_t input_points = 0;       // as given, outliers included
  // Input screening (EncodeOptions::remove_outliers, fix_inverted_normals).
  uint32_t outliers = 0;           // gross outliers found
  bool outliers_removed = false;   // true: left out of the encode; false with outliers > 0: kept
  double outlier_distance = 0;     // the farthest one's distance beyond the data's fences, model units
  double normal_orientation = 0;   // outward score in [-1, 1] (orientation.h); <= -0.4: inverted
  bool normals_inverted = false;   // the score says inverted
  bool normals_flipped = false;    // ... and the encoder flipped them
  uint32_t selection_points = 0;   // points curvature and subsampling saw (0: none ran)
  uint32_t kept_points = 0;        // after subsampling
  uint32_t merged_points = 0;      // kept points merged because they quantized to one cell
  uint32_t points = 0;             // N written
  // "target", "default" (default_points reached), "minimal-density",
  // "all-points"
  std::string stop_reason;
  double sigma_subsample = 0;      // model units
  double sigma = 0;                // reconstruction support, model units
  double delta = 0;
  uint32_t halved_offsurface = 0;  // off-surface points pulled in by the Carr check
  uint32_t smoothed_points = 0;    // kept points moved onto the MPU surface (smooth_centers)
  // The subsampling cost's density exponent used (EncodeOptions::
  // density_exponent; the chosen one when automatic); -1 when no point was
  // removed.
  double density_exponent = -1;
  uint64_t file_bytes = 0;
  uint64_t position_bytes = 0, normal_bytes = 0, halving_bytes = 0, coefficient_bytes = 0;
  // The coefficient coding written (EncodeOptions::coefficients, or
  // kPredictedModeFallback with coefficient_fallback saying why), and the
  // neighbour pairs of a kPredicted prediction (0 otherwise).
  CoefficientCoding coefficients;
  std::string coefficient_fallback;
  uint64_t prediction_pairs = 0;
  // Quality of the decoded function against the input points (spec'd in
  // fit/implicit/psnr.h), outliers left out when removed; the peak is the
  // bounding-box diagonal of the points that are not outliers.
  double psnr_db = 0;
  double psnr_between_centers_db = 0;
  uint64_t holes = 0;
  double fit_relative_residual = 0;  // of the interpolating solve
  std::string solver;
  // The fit method used (never kAutomatic); with kLeastSquares the input
  // points that took part, the iterations and |A lambda - b| / |b| of the
  // least-squares system.
  FitMethod fit = FitMethod::kInterpolate;
  uint32_t least_squares_points = 0;
  int least_squares_iterations = 0;
  double least_squares_relative_residual = 0;
  // The exact error of the file as written, with measure_exact_error: valid
  // when exact_measured; otherwise exact_error_status says why not (the
  // encode itself still succeeded).
  bool exact_measured = false;
  ExactErrorReport exact;
  std::string exact_error_status;
  // Seconds per stage.
  double t_screening = 0, t_curvature = 0, t_subsample = 0, t_geometry = 0, t_fit = 0,
         t_coefficients = 0, t_quality = 0, t_total = 0, t_exact = 0;
  // Automatic density_exponent: the selection and encoding of every
  // candidate (the stage times above are the kept candidate's).
  double t_candidates = 0;
};

// Encodes positions with their unit normals (same length, N >= 1, all finite,
// normals non-zero; kInvalidArgument otherwise). `report` may be null.
Result<Bytes> Encode(std::span<const Vec3> positions, std::span<const Vec3> normals,
                     const EncodeOptions& options, EncodeReport* report);

// The same, delivered to a sink (a file, a socket): the sink receives the
// whole file, in order, only once encoding has succeeded, so a failed encode
// writes nothing.
Status Encode(std::span<const Vec3> positions, std::span<const Vec3> normals,
              const EncodeOptions& options, const ByteSink& sink, EncodeReport* report);

// Goals instead of knobs. Curvature is computed once; the point count is then
// searched (doubling from a small count, then bisection in log n; each probe
// subsamples to its count and encodes) at the given bit depths and, with
// options.search_bit_depths, at cheaper ones; every other option as given:
//  - target_psnr_db > 0: the smallest file whose PSNR is >= the target;
//    kInvalidArgument naming the best PSNR reached when no count reaches it.
//  - target_bytes > 0: the highest PSNR whose file is <= target_bytes;
//    kInvalidArgument naming the smallest file when none fits.
// Exactly one target must be set. *choice (may be null) says what was chosen.
Result<Bytes> EncodeToTarget(std::span<const Vec3> positions, std::span<const Vec3> normals,
                             const EncodeOptions& options, double target_psnr_db,
                             uint64_t target_bytes, EncodeReport* report, std::string* choice);

}  // namespace csrbf

#endif  // CSRBF_ENCODER_H_
