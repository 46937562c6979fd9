// The exact two-sided error of a decoded surface against its input (module
// csrbf_metric, decoder side: no Eigen, no nanoflann, no encoder).
//
// The paper's PSNR (psnr.h, eq. 5) uses the first-order Taubin distance
// |f| / |grad f| at the input points, which is what the encoder minimizes and
// can flatter it. These figures measure true distances to the zero set
// {x : f(x) = 0}:
//
// Forward, input points -> decoded surface. Per point p, two searches, each
// ending on a point of f = 0:
//  (a) a safeguarded projection along the gradient: Newton steps on
//      h(t) = f(p + t n), n = grad f(p) / |grad f(p)|, toward the sign change
//      (bracketed once found, then Newton with bisection fallback), at most
//      kMaxLineEvaluations evaluations, never past `max_projection_distance`
//      and never through a point where the field is undefined (outside the
//      union of a CSRBF's supports); then foot-point steps (move toward p's
//      foot on the tangent plane at the found point, project back onto
//      f = 0, keep the result while it is nearer, with a secant share of
//      the step where the full one overshoots) so the point found is a
//      local nearest point, not merely one on the gradient line;
//  (b) the nearest point of the extracted mesh (exact point-to-triangle
//      distance through a box hierarchy over the triangles: a global search
//      that finds other sheets than the one the gradient line hits), moved
//      onto f = 0 by the same projection and foot-point steps. Skipped when
//      it lies within two mean mesh edges of (a)'s point (the same sheet,
//      so (b) would refine to the same foot point).
// The distance is the smaller of (a) and (b): both are distances to points
// of the zero set, hence upper bounds of the true distance, and each is
// exact at a local nearest point. A point where neither search ends on
// f = 0 takes its raw mesh distance (counted in `forward_mesh_only`); a
// point with neither and no mesh is unreachable: counted, left out of
// `forward`, and included at distance `peak` in `forward_with_penalty`.
// `forward_mesh` holds the raw distances to the mesh alone (what a cell
// locator on the extracted mesh measures), to show how the two agree.
//
// Reverse, decoded surface -> input. `reverse_samples` points drawn
// area-uniformly on the extracted mesh's triangles (systematically along the
// cumulative area from one seeded offset, then uniform in the triangle: the
// same samples every run, and each triangle's share within one sample),
// each moved onto f = 0 by the projection (a sample whose projection fails
// stays on its triangle, counted in `reverse_unprojected`), then measured
// against
//  - the input mesh when triangles are given: exact point-to-triangle;
//  - else the input points with normals, each taken as a disc in its tangent
//    plane whose radius is the distance to its nearest distinct input point:
//    sqrt(e^2 + max(0, t - r)^2) for the nearest point, with e the offset
//    along its normal and t the offset within its plane. Inside the sampled
//    surface this is the point-to-plane distance; far beyond the data (a cap
//    or sheet the input never had) it grows with the in-plane gap, which a
//    plain point-to-plane distance would report as zero;
//  - else (no normals) the distance to the nearest input point.
//
// Figures per direction: RMS, mean, p99 (nearest rank) and max; PSNR with
// the paper's peak (the bounding-box diagonal of the input points) both from
// the mean (psnr_db: the definition of eq. 5, comparable with the paper's
// figure) and from the RMS (rms_psnr_db). The symmetric figure is the worse
// (larger) of the two RMS; the Hausdorff distance is the larger of the two
// maxima. Units: the field's (model units for a decoded file); dB for PSNR.
//
// The mesh (Implicit overload) is ExtractMesh at `mesh_resolution`,
// `min_support_weight` and the coverage gate's settings, with linearly
// interpolated vertices (no root finding: every use of it ends with a
// projection onto f = 0), so `forward_mesh`
// measures that mesh, and the reverse direction the surface a user meshes.
//
// Cost: the mesh, plus per forward point about 5 field evaluations on a
// scan (bounded: kMaxLineEvaluations per projection, at most 16 accepted
// foot-point steps of at most 6 projections each) and one or two tree
// queries, and per reverse sample about 3 evaluations and one query.
// Measured on the bunny (35,947 points, 100,000 samples, resolution 256,
// 1.46 million triangles, one core): 2.0 s for the mesh and 2.4 s for the
// rest, about 230 MB at the peak; 128 halves it. `max_forward_points`
// caps the forward work with a deterministic, reported subset; the mesh
// grows with the surface area in cells, not with the input.
//
// Determinism: results depend only on the inputs and options, not on
// `threads` (each point's distance is computed alone; sums run in index
// order). Thread-safety: the functions share no state; with threads > 1 the
// field is called concurrently from several threads.
#ifndef CSRBF_EXACT_ERROR_H_
#define CSRBF_EXACT_ERROR_H_

#include <array>
#include <cstdint>
#include <functional>
#include <span>

#include "csrbf/implicit.h"
#include "csrbf/mesh.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// A scalar field as the metric sees it: writes f(x) and grad f(x), returns
// false where f is undefined (the projection never steps there). Must be
// callable concurrently when ExactErrorOptions::threads > 1.
using ScalarField = std::function<bool(const Vec3& x, double* value, Vec3* gradient)>;

// `f` as a ScalarField (f must outlive it). Undefined where no center is
// within sigma: there f = 0 and grad f = 0, the convention of ExtractMesh.
ScalarField FieldOf(const Implicit& f);

// The input the decoded surface is measured against.
struct ReferenceSurface {
  std::span<const Vec3> points;   // required (the forward direction's points)
  std::span<const Vec3> normals;  // empty, or one nonzero normal per point
  std::span<const std::array<uint32_t, 3>> triangles;  // empty, or the input mesh
};

struct ExactErrorOptions {
  // Grid cells along the longest side of the surface points' box for the
  // extracted mesh (MeshOptions::resolution; Implicit overload only).
  int mesh_resolution = 256;
  // MeshOptions::min_support_weight of that mesh (Implicit overload only).
  double min_support_weight = MeshOptions{}.min_support_weight;
  // MeshOptions::coverage_radius and coverage_neighbour of that mesh
  // (Implicit overload only; the gate is off by default).
  double coverage_radius = MeshOptions{}.coverage_radius;
  int coverage_neighbour = MeshOptions{}.coverage_neighbour;
  // Area-uniform samples of the decoded surface for the reverse direction.
  uint64_t reverse_samples = 100000;
  uint64_t seed = 1;
  // At most this many input points in the forward direction: above it, the
  // deterministic subset floor(i * n / cap) for i < cap (even coverage of
  // the input's order; ExactErrorReport::forward_points says how many).
  // 0: every input point.
  uint64_t max_forward_points = 100000;
  // Peak of the PSNR; 0: the bounding-box diagonal of reference.points.
  double peak = 0;
  // Longest move of one projection; 0: the peak.
  double max_projection_distance = 0;
  int threads = 1;  // 1..64
  // Implicit overload: a bound on the work a file can cause, in Implicit
  // center tests over every evaluation of f (the mesh's and the
  // projections'); a file whose sigma spans the model makes each
  // evaluation test all its centers. Past it: kLimitExceeded. 0: the
  // default mesh limit at mesh_resolution (MeshLimitsFor) plus
  // kExactCenterTestsPerPoint for each forward point and reverse sample.
  uint64_t max_center_tests = 0;
};

// The default evaluation work per forward point or reverse sample: about 5
// evaluations are needed, each testing ~300 centers on the models of
// ../shared/data (Implicit), so this is ~40 times what they use.
inline constexpr uint64_t kExactCenterTestsPerPoint = uint64_t{1} << 16;

// One direction's distances.
struct DistanceStats {
  uint64_t count = 0;  // distances measured (NaN figures when 0)
  double rms = 0, mean = 0, p99 = 0, max = 0;
  double psnr_db = 0;      // 20 log10(peak / mean): the paper's eq. 5 form
  double rms_psnr_db = 0;  // 20 log10(peak / rms)
};

struct ExactErrorReport {
  double peak = 0;
  int mesh_resolution = 0;         // of the extracted mesh; 0 when the caller gave it
  double mesh_min_support_weight = 0;  // its support-weight floor; 0 when the caller gave it
  double mesh_coverage_radius = 0;     // its coverage gate (0: off, or the caller gave it)
  uint64_t mesh_triangles = 0;
  double mesh_mean_edge = 0;       // mean edge length of the decoded mesh

  uint64_t input_points = 0;       // reference.points.size()
  uint64_t forward_points = 0;     // measured (the subset when capped)
  DistanceStats forward;           // over reached points
  DistanceStats forward_with_penalty;  // unreachable points at distance `peak`
  DistanceStats forward_mesh;      // raw distances to the extracted mesh
  uint64_t forward_unreachable = 0;
  uint64_t forward_mesh_only = 0;  // reached through the raw mesh distance only
  uint64_t forward_projected = 0;  // search (a) ended on f = 0

  DistanceStats reverse;
  uint64_t reverse_unprojected = 0;
  // "mesh", "points-with-normals" or "points": what the reverse measured to.
  const char* reverse_reference = "";

  // Implicit overload: the center tests spent (mesh and projections) and
  // the limit they ran under (ExactErrorOptions::max_center_tests).
  uint64_t center_tests = 0;
  uint64_t max_center_tests = 0;

  double symmetric_rms = 0;        // max(forward.rms, reverse.rms)
  double symmetric_psnr_db = 0;    // 20 log10(peak / symmetric_rms)
  double hausdorff = 0;            // max(forward.max, reverse.max)
};

// The search budget of one projection along a line (see above).
inline constexpr int kMaxLineEvaluations = 48;

// The general form: `decoded_mesh` is a triangulation of f = 0 (it may be
// empty: then nothing is sampled and forward points rely on projection).
// kInvalidArgument: no reference points, normals of the wrong count, a
// non-finite point, vertex or normal, a zero normal, a triangle index out
// of range (either mesh), a negative or non-finite peak or
// max_projection_distance, threads outside 1..64, more reverse_samples than
// a vector can hold (a 32-bit size_t).
Result<ExactErrorReport> MeasureExactError(const ScalarField& f, const TriangleMesh& decoded_mesh,
                                           const ReferenceSurface& reference,
                                           const ExactErrorOptions& options = {});

// For a decoded implicit: extracts the mesh of f = 0 near `surface_points`
// (a decoded file's positions) at options.mesh_resolution, then as above.
// Also ExtractMesh's errors (kLimitExceeded on a runaway mesh), and
// kLimitExceeded past options.max_center_tests.
Result<ExactErrorReport> MeasureExactError(const Implicit& f, std::span<const Vec3> surface_points,
                                           const ReferenceSurface& reference,
                                           const ExactErrorOptions& options = {});

}  // namespace csrbf

#endif  // CSRBF_EXACT_ERROR_H_
