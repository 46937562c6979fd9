// Principal curvatures of a scanned surface: an MPU implicit (Ohtake et al.
// 2003) fitted once to the full input, and the shape operator of any implicit
// (Kitago & Gopi 2006 §3.3, eq. 8; algorithms.md §2).
//
// Encoder side only (module csrbf_fit_curvature). Everything here is
// scale-invariant: lengths in MpuOptions are relative to the bounding-box
// diagonal of the input, so scaling the input by s scales every returned
// curvature by 1/s (and values by s) and changes nothing else beyond
// floating-point rounding. Internally the fit runs in normalized coordinates
// (bbox centre at the origin, diagonal 1).
//
// Thread-safety: functions are reentrant; a built MpuImplicit is immutable and
// may be evaluated from several threads at once.
#ifndef CSRBF_CURVATURE_H_
#define CSRBF_CURVATURE_H_

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "csrbf/principal_curvatures.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Parameters of the MPU fit (algorithms.md §2.2-§2.4). Defaults follow the MPU
// paper and the reimplementations cited in algorithms.md §2.8; sharp-feature
// functions are not used (curvature at a crease is undefined).
struct MpuOptions {
  // epsilon_0 of the error test: a cell is accepted when the largest Taubin
  // distance |Q| / |grad Q| of its points is at most this, as a fraction of
  // the bounding-box diagonal. 1e-4 rather than MPU's coarser 1e-3: the
  // curvature of a quadratic fit is biased by about (extent / radius)^2, and at
  // 1e-3 a torus tube's k is off by 2% at the median (measured).
  double max_error = 1e-4;
  // Cells at this depth (root = 0) are accepted whatever their error.
  int max_depth = 10;
  // N_min: a cell ball holding fewer input points grows until it holds this
  // many; such a cell is accepted without subdivision, because its children
  // could not use a more local fit. At least 10 (a quadric has 10 unknowns).
  int min_points = 15;
  // A cell whose ball holds fewer points than this is accepted whatever its
  // error. Its children's balls would hold about a quarter as many, fewer
  // than min_points, and would all be grown back to about the same points:
  // on a noisy scan the tree then went down to one leaf per input point
  // (bunny: 88k leaves for 36k points, 3x the time) with no gain in accuracy
  // on the analytic tests. 4 * min_points.
  uint32_t min_subdivide_points = 60;
  // Support radius R = support_factor * cell diagonal.
  double support_factor = 0.75;
  // The ball grows in steps of growth_step * R.
  double growth_step = 0.1;
  // A cell whose ball holds more points than this is subdivided without a
  // fit (unless at max_depth): such coarse cells essentially never pass the
  // error test on scans, and fitting them dominated the cost (every level
  // holds each point about 9 times). Accuracy can only gain.
  uint32_t max_fit_points = 1024;
  // Threads EstimateCurvatures evaluates with (the octree build is serial).
  int threads = 1;
  // Upper bound on the number of octree cells, against pathological input.
  uint32_t max_cells = 1u << 24;
  // Called during MpuImplicit::Build with the fraction of the octree's
  // volume settled so far (accepted leaves and discarded empty cells), 0..1,
  // non-decreasing, at most about 100 times; may be empty. Called from the
  // building thread.
  std::function<void(double)> progress;
};

// An MPU implicit f = sum_i w_i Q_i / sum_i w_i over accepted octree leaves,
// quadratic B-spline weights, general-quadric or bivariate-quadratic local
// fits, f > 0 outside (the side the normals point to).
class MpuImplicit {
 public:
  // Fits to `points` with unit outward `normals` (same length, at least
  // options.min_points points, all finite). Memory is O(points + cells).
  // Errors: kInvalidArgument (sizes, non-finite input, bad options, all
  // points coincident), kLimitExceeded (more than max_cells cells).
  static Result<MpuImplicit> Build(std::span<const Vec3> points,
                                   std::span<const Vec3> normals,
                                   const MpuOptions& options);

  MpuImplicit(MpuImplicit&&) noexcept;
  MpuImplicit& operator=(MpuImplicit&&) noexcept;
  ~MpuImplicit();

  // f, grad f and Hessian f at x, in the input's units. Outside every leaf
  // support the value is +1e30 with zero derivatives (as in the MPU paper).
  // The weights are C1, so the Hessian jumps slightly across leaf spheres
  // (algorithms.md §2.6); at the data points the jumps are small.
  ImplicitJet Evaluate(const Vec3& x) const;

  size_t leaf_count() const;
  size_t cell_count() const;

 private:
  static Result<MpuImplicit> BuildUnguarded(std::span<const Vec3> points,
                                            std::span<const Vec3> normals,
                                            const MpuOptions& options);
  struct Impl;
  explicit MpuImplicit(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Fits an MPU implicit to the whole input once and returns the principal
// curvatures at every input point (the paper's "Curvature Estimation").
// A point where the fitted gradient vanishes (never seen on real data) gets
// (0, 0). Errors: as MpuImplicit::Build.
Result<std::vector<PrincipalCurvatures>> EstimateCurvatures(std::span<const Vec3> points,
                                                            std::span<const Vec3> normals,
                                                            const MpuOptions& options);

// The principal curvatures of an already built MPU implicit at `points`, on
// `threads` threads (1..256; the result does not depend on it): the second
// half of EstimateCurvatures, for callers that keep the implicit (the encoder
// smooths its kept points onto it). A vanishing gradient gives (0, 0).
// `progress` (may be empty) is called from the calling thread with the
// fraction of points done, 0..1, non-decreasing, at most about 100 times.
std::vector<PrincipalCurvatures> CurvaturesOf(
    const MpuImplicit& implicit, std::span<const Vec3> points, int threads = 1,
    const std::function<void(double)>& progress = nullptr);

// max(|k1|, |k2|) of each element: what Subsample() takes.
std::vector<double> MaxAbsCurvatures(std::span<const PrincipalCurvatures> curvatures);

}  // namespace csrbf

#endif  // CSRBF_CURVATURE_H_
