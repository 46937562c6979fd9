// MeasureExactError: forward and reverse distances between a decoded zero set
// and its input (contract and rules in exact_error.h).
//
// Every per-point distance is computed on its own into a slot of its index,
// and the statistics run over the slots in index order afterwards, so the
// figures do not depend on the thread count.
#include "csrbf/exact_error.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "csrbf/psnr.h"
#include "fit/metric/box_tree.h"
#include "fit/metric/surface_sampling.h"
#include "fit/metric/triangle_distance.h"
#include "fit/metric/zero_set_projection.h"
#include "format/iterator_at.h"
#include "format/parallel_blocks.h"  // header-only: ParallelBlocks, no encoder symbols

namespace csrbf {

using metric_internal::BoxTree;
using metric_internal::ClosestPointOnTriangle;
using metric_internal::Finite;
using metric_internal::ProjectAlongGradient;
using metric_internal::ProjectionLimits;
using metric_internal::RefineFootPoint;
using metric_internal::SampleByArea;
using metric_internal::SquaredDistanceToTriangle;
using metric_internal::SurfacePoint;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Items per parallel block (fixed, so the partition depends on n only).
constexpr size_t kBlock = 1024;
// The line search's convergence step, relative to the peak: far below any
// error worth reporting (1e-12 of the diagonal is 240 dB) and far above the
// rounding of coordinates.
constexpr double kRelativeTolerance = 1e-12;
// A reverse sample only needs to be on f = 0 far below the distances it
// then measures: 1e-9 of the diagonal (180 dB) saves a Newton step each.
constexpr double kReverseRelativeTolerance = 1e-9;
// Search (b) is skipped when the mesh's nearest point lies within this many
// mean mesh edges of search (a)'s foot point: the same sheet, so (b) would
// refine to the same local nearest point.
constexpr double kSameSheetEdges = 2.0;

using Triangles = std::span<const std::array<uint32_t, 3>>;

DistanceStats Summarize(std::vector<double> d, double peak) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) {
    s.rms = s.mean = s.p99 = s.max = s.psnr_db = s.rms_psnr_db = kNaN;
    return s;
  }
  double sum = 0, sum2 = 0;
  for (double v : d) {
    sum += v;
    sum2 += v * v;
    s.max = std::max(s.max, v);
  }
  const double n = double(d.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  // Nearest rank: the smallest value with at least 99% of the values <= it.
  const size_t rank = size_t(std::ceil(0.99 * n)) - 1;
  std::nth_element(d.begin(), IteratorAt(d, rank), d.end());
  s.p99 = d[rank];
  s.psnr_db = PsnrFromDistance(peak, s.mean);
  s.rms_psnr_db = PsnrFromDistance(peak, s.rms);
  return s;
}

Status CheckFinite(std::span<const Vec3> points, const char* what) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (!Finite(points[i]))
      return Status(ErrorCode::kInvalidArgument,
                    std::string("exact error: ") + what + " " + std::to_string(i) + " is not finite");
  }
  return Status::Ok();
}

Status CheckTriangles(Triangles t, size_t vertices, const char* what) {
  for (size_t k = 0; k < t.size(); ++k) {
    for (uint32_t v : t[k]) {
      if (v >= vertices)
        return Status(ErrorCode::kInvalidArgument,
                      std::string("exact error: ") + what + " triangle " + std::to_string(k) +
                          " indexes vertex " + std::to_string(v) + " of " +
                          std::to_string(vertices));
    }
  }
  return Status::Ok();
}

// The triangles of one mesh with their hierarchy, for nearest-point queries.
class NearestTriangle {
 public:
  NearestTriangle(std::span<const Vec3> vertices, Triangles triangles)
      : vertices_(vertices), triangles_(triangles) {
    std::vector<Box> boxes(triangles.size());
    for (size_t k = 0; k < triangles.size(); ++k) {
      const Vec3 corners[3] = {At(k, 0), At(k, 1), At(k, 2)};
      boxes[k] = BoundingBox(corners);
    }
    tree_ = BoxTree(boxes);
  }
  // The nearest point of the mesh to p (empty mesh: false).
  bool Closest(const Vec3& p, Vec3* closest) const {
    double best2 = kInf;
    const uint32_t k = tree_.Nearest(
        p, [&](uint32_t t) { return SquaredDistanceToTriangle(p, At(t, 0), At(t, 1), At(t, 2)); },
        &best2);
    if (k == BoxTree::kNone) return false;
    *closest = ClosestPointOnTriangle(p, At(k, 0), At(k, 1), At(k, 2));
    return true;
  }

 private:
  const Vec3& At(size_t k, size_t corner) const { return vertices_[triangles_[k][corner]]; }
  std::span<const Vec3> vertices_;
  Triangles triangles_;
  BoxTree tree_;
};

class NearestPoint {
 public:
  explicit NearestPoint(std::span<const Vec3> points) : points_(points) {
    std::vector<Box> boxes(points.size());
    for (size_t i = 0; i < points.size(); ++i) boxes[i] = {points[i], points[i]};
    tree_ = BoxTree(boxes);
  }
  // The nearest point's index; `distinct`: the nearest at a distance > 0.
  uint32_t Nearest(const Vec3& p, bool distinct = false) const {
    double best2 = kInf;
    return tree_.Nearest(
        p,
        [&](uint32_t i) {
          const double d2 = SquaredDistance(p, points_[i]);
          return distinct && d2 == 0 ? kInf : d2;
        },
        &best2);
  }

 private:
  std::span<const Vec3> points_;
  BoxTree tree_;
};

double MeanEdgeLength(const TriangleMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    for (size_t e = 0; e < 3; ++e)
      sum += Norm(mesh.vertices[t[(e + 1) % 3]] - mesh.vertices[t[e]]);
  }
  return mesh.triangles.empty() ? 0.0 : sum / (3.0 * double(mesh.triangles.size()));
}

template <typename Fn>
void ForEachParallel(size_t n, int threads, Fn&& fn) {
  const size_t blocks = (n + kBlock - 1) / kBlock;
  ParallelBlocks(blocks, int(std::min<size_t>(size_t(threads), std::max<size_t>(blocks, 1))),
                 [&](size_t, size_t b, size_t e) {
                   for (size_t i = b * kBlock; i < std::min(n, e * kBlock); ++i) fn(i);
                 });
}

enum class Reach : uint8_t { kSurface, kMeshOnly, kUnreachable };

struct ForwardPoint {
  double distance = kNaN;  // to the zero set (kSurface) or the raw mesh (kMeshOnly)
  double mesh = kNaN;      // raw distance to the mesh, when there is one
  Reach reach = Reach::kUnreachable;
  bool projected = false;  // search (a) ended on f = 0
};

ForwardPoint MeasureForward(const ScalarField& f, const NearestTriangle& mesh, double same_sheet,
                            const Vec3& p, const ProjectionLimits& limits) {
  ForwardPoint r;
  double best = kInf;
  std::optional<SurfacePoint> a = ProjectAlongGradient(f, p, limits);
  if (a) {
    a = RefineFootPoint(f, p, *a, limits);
    best = Norm(p - a->x);
    r.projected = true;
    r.reach = Reach::kSurface;
  }
  Vec3 m;
  if (mesh.Closest(p, &m)) {
    r.mesh = Norm(p - m);
    if (!a || Norm(m - a->x) > same_sheet) {
      if (std::optional<SurfacePoint> b = ProjectAlongGradient(f, m, limits)) {
        best = std::min(best, Norm(p - RefineFootPoint(f, p, *b, limits).x));
        r.reach = Reach::kSurface;
      } else if (r.mesh < best) {
        best = r.mesh;  // (b) failed: the raw mesh distance stands in for it
        r.reach = Reach::kMeshOnly;
      }
    }
  }
  if (r.reach != Reach::kUnreachable) r.distance = best;
  return r;
}

// The reverse distance of a point on the decoded surface to the reference.
class ReferenceDistance {
 public:
  explicit ReferenceDistance(const ReferenceSurface& ref) : ref_(ref) {
    if (!ref.triangles.empty()) {
      triangles_.emplace(ref.points, ref.triangles);
      return;
    }
    points_.emplace(ref.points);
    if (!ref.normals.empty()) {
      radius_.resize(ref.points.size());
      for (size_t i = 0; i < ref.points.size(); ++i) {
        const uint32_t j = points_->Nearest(ref.points[i], /*distinct=*/true);
        radius_[i] = j == BoxTree::kNone ? 0.0 : Norm(ref.points[j] - ref.points[i]);
      }
    }
  }
  const char* kind() const {
    return !ref_.triangles.empty() ? "mesh" : !ref_.normals.empty() ? "points-with-normals" : "points";
  }
  double operator()(const Vec3& x) const {
    if (triangles_) {
      Vec3 c;
      return triangles_->Closest(x, &c) ? Norm(x - c) : kNaN;
    }
    const uint32_t q = points_->Nearest(x);
    if (q == BoxTree::kNone) return kNaN;
    const Vec3 d = x - ref_.points[q];
    if (radius_.empty()) return Norm(d);
    // The disc of exact_error.h: offset e along the normal, t within the plane.
    const Vec3& n = ref_.normals[q];
    const double e = Dot(d, n) / Norm(n);
    const double t = std::sqrt(std::max(0.0, Dot(d, d) - e * e));
    const double gap = std::max(0.0, t - radius_[q]);
    return std::sqrt(e * e + gap * gap);
  }

 private:
  const ReferenceSurface& ref_;
  std::optional<NearestTriangle> triangles_;  // with reference triangles
  std::optional<NearestPoint> points_;        // without
  std::vector<double> radius_;
};

}  // namespace

ScalarField FieldOf(const Implicit& f) {
  return [&f](const Vec3& x, double* value, Vec3* gradient) {
    *value = f.ValueAndGradient(x, gradient);
    // No center within sigma gives exactly 0 and a zero gradient (mesh.h).
    return !(*value == 0.0 && gradient->x == 0.0 && gradient->y == 0.0 && gradient->z == 0.0);
  };
}

Result<ExactErrorReport> MeasureExactError(const ScalarField& f, const TriangleMesh& decoded_mesh,
                                           const ReferenceSurface& ref,
                                           const ExactErrorOptions& o) {
  if (ref.points.empty())
    return Status(ErrorCode::kInvalidArgument, "exact error: no reference points");
  if (!ref.normals.empty() && ref.normals.size() != ref.points.size())
    return Status(ErrorCode::kInvalidArgument, "exact error: normals and points differ in count");
  if (o.threads < 1 || o.threads > 64)
    return Status(ErrorCode::kInvalidArgument, "exact error: threads must be 1..64");
  if (!(o.peak >= 0) || !std::isfinite(o.peak) || !(o.max_projection_distance >= 0) ||
      !std::isfinite(o.max_projection_distance))
    return Status(ErrorCode::kInvalidArgument,
                  "exact error: peak and max_projection_distance must be finite and >= 0");
  // The samples are held in memory: a count no vector can hold (a 32-bit
  // size_t) is refused, not truncated.
  if (o.reverse_samples > std::vector<Vec3>().max_size())
    return Status(ErrorCode::kInvalidArgument,
                  "exact error: reverse_samples " + std::to_string(o.reverse_samples) +
                      " is more than this platform can hold");
  CSRBF_RETURN_IF_ERROR(CheckFinite(ref.points, "reference point"));
  CSRBF_RETURN_IF_ERROR(CheckFinite(ref.normals, "reference normal"));
  for (size_t i = 0; i < ref.normals.size(); ++i) {
    if (!(Norm(ref.normals[i]) > 0))
      return Status(ErrorCode::kInvalidArgument,
                    "exact error: reference normal " + std::to_string(i) + " is zero");
  }
  CSRBF_RETURN_IF_ERROR(CheckFinite(decoded_mesh.vertices, "decoded mesh vertex"));
  CSRBF_RETURN_IF_ERROR(CheckTriangles(ref.triangles, ref.points.size(), "reference"));
  CSRBF_RETURN_IF_ERROR(
      CheckTriangles(decoded_mesh.triangles, decoded_mesh.vertices.size(), "decoded mesh"));

  ExactErrorReport r;
  r.peak = o.peak > 0 ? o.peak : BoundingBoxDiagonal(ref.points);
  const double scale = r.peak > 0 ? r.peak : 1.0;
  ProjectionLimits limits;
  limits.reach = o.max_projection_distance > 0 ? o.max_projection_distance : scale;
  limits.tolerance = kRelativeTolerance * scale;
  r.mesh_triangles = decoded_mesh.triangles.size();
  r.mesh_mean_edge = MeanEdgeLength(decoded_mesh);
  const NearestTriangle mesh(decoded_mesh.vertices, decoded_mesh.triangles);

  // Forward, over the (possibly capped) input points.
  const size_t n = ref.points.size();
  const size_t m = o.max_forward_points > 0 && o.max_forward_points < n
                       ? static_cast<size_t>(o.max_forward_points)  // < n, so it fits size_t
                       : n;
  r.input_points = n;
  r.forward_points = m;
  std::vector<ForwardPoint> fwd(m);
  ForEachParallel(m, o.threads, [&](size_t i) {
    const size_t index = m == n ? i : size_t(uint64_t(i) * n / m);
    fwd[i] = MeasureForward(f, mesh, kSameSheetEdges * r.mesh_mean_edge, ref.points[index], limits);
  });
  std::vector<double> reached, penalized, to_mesh;
  reached.reserve(m);
  penalized.reserve(m);
  for (const ForwardPoint& p : fwd) {
    if (p.projected) ++r.forward_projected;
    if (p.reach == Reach::kMeshOnly) ++r.forward_mesh_only;
    if (p.reach == Reach::kUnreachable) {
      ++r.forward_unreachable;
      penalized.push_back(r.peak);
    } else {
      reached.push_back(p.distance);
      penalized.push_back(p.distance);
    }
    if (!std::isnan(p.mesh)) to_mesh.push_back(p.mesh);
  }
  r.forward = Summarize(std::move(reached), r.peak);
  r.forward_with_penalty = Summarize(std::move(penalized), r.peak);
  r.forward_mesh = Summarize(std::move(to_mesh), r.peak);

  // Reverse, from area-uniform samples of the decoded mesh.
  const std::vector<Vec3> samples =  // reverse_samples fits size_t (checked above)
      SampleByArea(decoded_mesh, static_cast<size_t>(o.reverse_samples), o.seed);
  const ReferenceDistance to_reference(ref);
  r.reverse_reference = to_reference.kind();
  std::vector<double> rev(samples.size());
  std::vector<uint8_t> unprojected(samples.size(), 0);
  ProjectionLimits onto_surface = limits;
  onto_surface.tolerance = kReverseRelativeTolerance * scale;
  ForEachParallel(samples.size(), o.threads, [&](size_t i) {
    std::optional<SurfacePoint> on = ProjectAlongGradient(f, samples[i], onto_surface);
    unprojected[i] = !on;
    rev[i] = to_reference(on ? on->x : samples[i]);
  });
  for (uint8_t u : unprojected) r.reverse_unprojected += u;
  r.reverse = Summarize(std::move(rev), r.peak);

  r.symmetric_rms = std::max(r.forward.rms, r.reverse.rms);
  r.symmetric_psnr_db = PsnrFromDistance(r.peak, r.symmetric_rms);
  r.hausdorff = std::max(r.forward.max, r.reverse.max);
  if (r.forward.count == 0 || r.reverse.count == 0) {
    r.symmetric_rms = r.symmetric_psnr_db = r.hausdorff = kNaN;  // one direction says nothing
  }
  return r;
}

Result<ExactErrorReport> MeasureExactError(const Implicit& f, std::span<const Vec3> surface_points,
                                           const ReferenceSurface& reference,
                                           const ExactErrorOptions& o) {
  MeshOptions mo;
  mo.resolution = o.mesh_resolution;
  mo.min_support_weight = o.min_support_weight;
  mo.coverage_radius = o.coverage_radius;
  mo.coverage_neighbour = o.coverage_neighbour;
  // Every use of the mesh ends with a projection onto f = 0, so its vertices
  // need not be root-found (which costs 4x the extraction).
  mo.refine_vertices = false;
  mo.compute_normals = false;
  const uint64_t points =
      o.max_forward_points > 0 ? std::min<uint64_t>(o.max_forward_points, reference.points.size())
                               : reference.points.size();
  const uint64_t limit = o.max_center_tests
                             ? o.max_center_tests
                             : MeshLimitsFor(mo).center_tests +
                                   kExactCenterTestsPerPoint * (points + o.reverse_samples);
  mo.max_center_tests = std::min(limit, kMaxMeshCenterTests);
  MeshWork work;
  CSRBF_ASSIGN_OR_RETURN(TriangleMesh mesh, ExtractMesh(f, surface_points, mo, &work));
  // The projections share what the mesh left. Past the limit the field is
  // undefined everywhere, so the remaining searches end at once.
  std::atomic<uint64_t> used{work.center_tests};
  const ScalarField counted = [&f, &used, limit](const Vec3& x, double* value, Vec3* gradient) {
    if (used.load(std::memory_order_relaxed) > limit) return false;
    uint64_t tests = 0;
    *value = f.ValueAndGradient(x, gradient, &tests);
    used.fetch_add(tests, std::memory_order_relaxed);
    return !(*value == 0.0 && gradient->x == 0.0 && gradient->y == 0.0 && gradient->z == 0.0);
  };
  CSRBF_ASSIGN_OR_RETURN(ExactErrorReport r, MeasureExactError(counted, mesh, reference, o));
  if (used.load() > limit)
    return Status(ErrorCode::kLimitExceeded,
                  "exact error: more than " + std::to_string(limit) +
                      " center tests (evaluation work) for " + std::to_string(points) +
                      " points and " + std::to_string(o.reverse_samples) +
                      " samples; this file's sigma makes each evaluation test many of its " +
                      std::to_string(f.size()) +
                      " centers (raise ExactErrorOptions::max_center_tests)");
  r.mesh_resolution = o.mesh_resolution;
  r.mesh_min_support_weight = o.min_support_weight;
  r.mesh_coverage_radius = o.coverage_radius;
  r.center_tests = used.load();
  r.max_center_tests = limit;
  return r;
}

}  // namespace csrbf
