// The exact metric on fields whose distances are known: points at a known
// offset t along the normal of a smooth surface are at distance |t| from it
// while |t| stays below the radii of curvature (and for any t > 0 outside a
// convex surface). Exact implicits (sphere, ellipsoid, torus, plane patch)
// through the ScalarField interface, and a CSRBF Implicit.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "csrbf/exact_error.h"
#include "fit/metric/surface_sampling.h"
#include "fit/metric/zero_set_projection.h"
#include "tests/codec/test_seed.h"
#include "tests/mesh/shapes_fit.h"

namespace csrbf {
namespace {

using metric_internal::ProjectAlongGradient;
using metric_internal::ProjectionLimits;
using metric_internal::RefineFootPoint;
using metric_internal::SplitMix64;

constexpr double kPi = 3.14159265358979323846;

struct Shape {
  const char* name;
  ScalarField field;
  // Surface point and unit outward normal at parameters (u, v) in [0, 1)^2.
  std::function<void(double u, double v, Vec3* x, Vec3* n)> at;
  std::vector<double> offsets;  // within the radii of curvature
};

Shape SphereSdf() {
  return {"sphere |x| - 1",
          [](const Vec3& x, double* f, Vec3* g) {
            const double r = Norm(x);
            *f = r - 1;
            *g = (1 / r) * x;
            return r > 0;
          },
          [](double u, double v, Vec3* x, Vec3* n) {
            const double z = 2 * v - 1, s = std::sqrt(1 - z * z), a = 2 * kPi * u;
            *n = *x = {s * std::cos(a), s * std::sin(a), z};
          },
          {-0.5, -0.01, 1e-4, 0.02, 0.7}};
}

// Not a distance function: the metric must find the distance anyway.
Shape SphereAlgebraic() {
  Shape s = SphereSdf();
  s.name = "sphere |x|^2 - 4";
  s.field = [](const Vec3& x, double* f, Vec3* g) {
    *f = Dot(x, x) - 4;
    *g = 2 * x;
    return true;
  };
  auto unit = s.at;
  s.at = [unit](double u, double v, Vec3* x, Vec3* n) {
    unit(u, v, x, n);
    *x = 2 * *x;
  };
  s.offsets = {-0.3, -0.01, 0.003, 0.25};
  return s;
}

// The gradient line of an off-surface point misses its nearest point here:
// only the foot-point steps reach it.
Shape Ellipsoid() {
  constexpr double a = 1, b = 0.7, c = 0.5;
  return {"ellipsoid 1 x 0.7 x 0.5",
          [](const Vec3& x, double* f, Vec3* g) {
            *f = x.x * x.x / (a * a) + x.y * x.y / (b * b) + x.z * x.z / (c * c) - 1;
            *g = {2 * x.x / (a * a), 2 * x.y / (b * b), 2 * x.z / (c * c)};
            return true;
          },
          [](double u, double v, Vec3* x, Vec3* n) {
            const double z = 2 * v - 1, s = std::sqrt(1 - z * z), t = 2 * kPi * u;
            *x = {a * s * std::cos(t), b * s * std::sin(t), c * z};
            const Vec3 g{x->x / (a * a), x->y / (b * b), x->z / (c * c)};
            *n = (1 / Norm(g)) * g;
          },
          // Smallest radius of curvature c^2 / a = 0.25.
          {-0.05, -0.002, 0.001, 0.03, 0.4}};
}

Shape TorusSdf() {
  constexpr double R = 1, r = 0.35;
  return {"torus R 1 r 0.35",
          [](const Vec3& x, double* f, Vec3* g) {
            const double rho = std::hypot(x.x, x.y);
            const double dx = rho - R, len = std::hypot(dx, x.z);
            *f = len - r;
            if (!(rho > 0 && len > 0)) return false;
            *g = {dx / len * x.x / rho, dx / len * x.y / rho, x.z / len};
            return true;
          },
          [](double u, double v, Vec3* x, Vec3* n) {
            const double a = 2 * kPi * u, b = 2 * kPi * v;
            *n = {std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), std::sin(b)};
            *x = {R * std::cos(a) + r * n->x, R * std::sin(a) + r * n->y, r * n->z};
          },
          // Inward below r = 0.35; outward below R - r = 0.65 (the hole).
          {-0.3, -0.01, 2e-4, 0.05, 0.5}};
}

// f = z, defined only over the square |x|, |y| <= 1: a patch with edges.
ScalarField PlanePatch() {
  return [](const Vec3& x, double* f, Vec3* g) {
    *f = x.z;
    *g = {0, 0, 1};
    return std::fabs(x.x) <= 1 && std::fabs(x.y) <= 1;
  };
}

// A triangulated (u, v) grid of the shape's surface (vertices on it).
TriangleMesh GridMesh(const Shape& s, int nu, int nv) {
  TriangleMesh m;
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      Vec3 x, n;
      s.at(double(i) / nu, std::clamp(double(j) / nv, 1e-9, 1 - 1e-9), &x, &n);
      m.vertices.push_back(x);
    }
  }
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const uint32_t a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  }
  return m;
}

std::vector<Vec3> OffsetPoints(const Shape& s, double t, int count, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Vec3> p;
  for (int k = 0; k < count; ++k) {
    Vec3 x, n;
    s.at(rng.Uniform(), 0.02 + 0.96 * rng.Uniform(), &x, &n);
    p.push_back(x + t * n);
  }
  return p;
}

std::vector<Shape> Shapes() { return {SphereSdf(), SphereAlgebraic(), Ellipsoid(), TorusSdf()}; }

TEST(ExactErrorAnalytic, ProjectionFindsTheDistanceOfPointsAtKnownOffsets) {
  ProjectionLimits limits;
  limits.reach = 4;
  limits.tolerance = 1e-13;
  for (const Shape& s : Shapes()) {
    for (double t : s.offsets) {
      for (const Vec3& p : OffsetPoints(s, t, 200, testing::TestSeed())) {
        std::optional<metric_internal::SurfacePoint> x = ProjectAlongGradient(s.field, p, limits);
        ASSERT_TRUE(x) << s.name << " offset " << t;
        const Vec3 foot = RefineFootPoint(s.field, p, *x, limits).x;
        double f = 0;
        Vec3 g;
        s.field(foot, &f, &g);
        EXPECT_LT(std::fabs(f) / Norm(g), 1e-12) << s.name;  // on the surface
        EXPECT_NEAR(Norm(p - foot), std::fabs(t), 1e-6 * std::fabs(t)) << s.name << " offset " << t;
      }
    }
  }
}

// The same through MeasureExactError, without a mesh (projection only) and
// with a coarse mesh of the surface (the mesh search must not spoil it).
TEST(ExactErrorAnalytic, ForwardFiguresAreTheOffsets) {
  for (const Shape& s : Shapes()) {
    const TriangleMesh mesh = GridMesh(s, 48, 24);
    for (double t : s.offsets) {
      const std::vector<Vec3> p = OffsetPoints(s, t, 300, testing::TestSeed() + 3);
      for (const TriangleMesh* m : {static_cast<const TriangleMesh*>(nullptr), &mesh}) {
        ExactErrorOptions o;
        o.reverse_samples = 0;
        o.peak = 4;
        auto r = MeasureExactError(s.field, m ? *m : TriangleMesh{}, {p, {}, {}}, o);
        ASSERT_TRUE(r.ok()) << r.status().ToString();
        const double tol = 1e-6 * std::fabs(t);
        EXPECT_EQ(r->forward.count, p.size()) << s.name;
        EXPECT_EQ(r->forward_unreachable, 0u);
        EXPECT_EQ(r->forward_mesh_only, 0u);
        EXPECT_NEAR(r->forward.mean, std::fabs(t), tol) << s.name << " offset " << t;
        EXPECT_NEAR(r->forward.rms, std::fabs(t), tol);
        EXPECT_NEAR(r->forward.max, std::fabs(t), tol);
        EXPECT_NEAR(r->forward.p99, std::fabs(t), tol);
        EXPECT_NEAR(r->forward.psnr_db, 20 * std::log10(4 / std::fabs(t)), 1e-5);
        if (m) {
          // The raw mesh distance differs by at most the chord sag.
          EXPECT_EQ(r->forward_mesh.count, p.size());
          EXPECT_NEAR(r->forward_mesh.mean, std::fabs(t), 0.02) << s.name;
        }
      }
    }
  }
}

TEST(ExactErrorAnalytic, PlanePatchEdgesAndUnreachablePoints) {
  TriangleMesh patch;
  patch.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  patch.triangles = {{0, 1, 2}, {0, 2, 3}};
  // Above the patch at 0.03; beside it, 2 from its edge (the projection
  // leaves the field's domain, the mesh finds the edge); far outside with
  // no mesh: unreachable.
  const std::vector<Vec3> inside = {{0.2, 0.3, 0.03}, {-0.9, 0.5, -0.03}, {0.99, -0.99, 0.03}};
  ExactErrorOptions o;
  o.peak = 10;
  o.reverse_samples = 1000;
  auto r = MeasureExactError(PlanePatch(), patch, {inside, {}, {}}, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->forward.max, 0.03, 1e-15);
  EXPECT_NEAR(r->forward.mean, 0.03, 1e-15);

  const std::vector<Vec3> beside = {{3, 0, 0}};
  r = MeasureExactError(PlanePatch(), patch, {beside, {}, {}}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->forward_projected, 0u);
  EXPECT_EQ(r->forward_unreachable, 0u);
  EXPECT_DOUBLE_EQ(r->forward.max, 2.0);

  std::vector<Vec3> mixed = inside;
  mixed.push_back({3, 0, 0.5});
  r = MeasureExactError(PlanePatch(), TriangleMesh{}, {mixed, {}, {}}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->forward_points, 4u);
  EXPECT_EQ(r->forward_unreachable, 1u);
  EXPECT_EQ(r->forward.count, 3u);
  EXPECT_NEAR(r->forward.mean, 0.03, 1e-15);
  // The penalty figure counts the unreachable point at the peak.
  EXPECT_EQ(r->forward_with_penalty.count, 4u);
  EXPECT_NEAR(r->forward_with_penalty.mean, (3 * 0.03 + 10) / 4, 1e-14);
  EXPECT_EQ(r->forward_with_penalty.max, 10);
  // No mesh: nothing to sample, so no reverse or symmetric figure.
  EXPECT_EQ(r->reverse.count, 0u);
  EXPECT_TRUE(std::isnan(r->reverse.rms));
  EXPECT_TRUE(std::isnan(r->hausdorff));
}

// Reverse: the decoded patch at z = 0 against an input 0.05 above it, as a
// mesh and as points with normals; then an input covering only half the
// patch, where the other half is a sheet the input never had.
TEST(ExactErrorAnalytic, ReverseDistancesToMeshAndPointInputs) {
  TriangleMesh patch;
  patch.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  patch.triangles = {{0, 1, 2}, {0, 2, 3}};
  std::vector<Vec3> ref_vertices = {{-2, -2, 0.05}, {2, -2, 0.05}, {2, 2, 0.05}, {-2, 2, 0.05}};
  std::vector<std::array<uint32_t, 3>> ref_triangles = {{0, 1, 2}, {0, 2, 3}};
  ExactErrorOptions o;
  o.peak = 1;
  o.reverse_samples = 5000;
  auto r = MeasureExactError(PlanePatch(), patch, {ref_vertices, {}, ref_triangles}, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_STREQ(r->reverse_reference, "mesh");
  EXPECT_EQ(r->reverse.count, 5000u);
  EXPECT_EQ(r->reverse_unprojected, 0u);
  EXPECT_NEAR(r->reverse.mean, 0.05, 1e-12);
  EXPECT_NEAR(r->reverse.max, 0.05, 1e-12);

  // A grid of points at spacing 0.1 with normals (0, 0, 1): each a disc of
  // radius 0.1, which covers the plane.
  std::vector<Vec3> grid, up;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      grid.push_back({0.1 * i, 0.1 * j, 0.05});
      up.push_back({0, 0, 1});
    }
  r = MeasureExactError(PlanePatch(), patch, {grid, up, {}}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_STREQ(r->reverse_reference, "points-with-normals");
  EXPECT_NEAR(r->reverse.mean, 0.05, 1e-12);
  EXPECT_NEAR(r->reverse.max, 0.05, 1e-12);

  // Only x <= 0 sampled: the half-patch at x > 0 is up to 1 from the data
  // in the plane, and the disc rule says so (point-to-plane would say 0.05):
  // at most the offset 0.05 with the in-plane gap to the farthest corner's
  // nearest point, less the disc radius 0.1.
  std::vector<Vec3> half, half_up;
  for (size_t k = 0; k < grid.size(); ++k)
    if (grid[k].x <= 1e-9) {
      half.push_back(grid[k]);
      half_up.push_back(up[k]);
    }
  r = MeasureExactError(PlanePatch(), patch, {half, half_up, {}}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->reverse.max, 0.85);
  EXPECT_LT(r->reverse.max, std::hypot(0.05, std::hypot(1.0, 0.05) - 0.1) + 1e-9);
  EXPECT_GT(r->reverse.mean, 0.2);
  EXPECT_DOUBLE_EQ(r->hausdorff, std::max(r->forward.max, r->reverse.max));
  EXPECT_DOUBLE_EQ(r->symmetric_rms, std::max(r->forward.rms, r->reverse.rms));
}

// A CSRBF Implicit: points offset along the normal of its own zero set are
// at exactly that distance from it, through mesh extraction, projection and
// both searches.
TEST(ExactErrorCsrbf, OffsetsFromTheZeroSetOfAFittedSphere) {
  const testing_mesh::FittedShape s = testing_mesh::FitSphere();
  const ScalarField field = FieldOf(s.f);
  ProjectionLimits limits;
  limits.reach = 0.5;
  for (double t : {-0.01, 0.002, 0.01}) {
    std::vector<Vec3> p;
    for (size_t k = 0; k < s.points.size(); k += 3) {
      // A point of the zero set near the k-th input point, and its normal.
      std::optional<metric_internal::SurfacePoint> x =
          ProjectAlongGradient(field, 1.001 * s.points[k], limits);
      ASSERT_TRUE(x);
      Vec3 g;
      s.f.ValueAndGradient(x->x, &g);
      p.push_back(x->x + (t / Norm(g)) * g);
    }
    ExactErrorOptions o;
    o.mesh_resolution = 48;
    o.reverse_samples = 2000;
    auto r = MeasureExactError(s.f, s.points, {p, {}, {}}, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->mesh_resolution, 48);
    EXPECT_GT(r->mesh_triangles, 1000u);
    EXPECT_EQ(r->forward_unreachable, 0u);
    EXPECT_EQ(r->forward_projected, p.size());
    EXPECT_NEAR(r->forward.mean, std::fabs(t), 1e-6 * std::fabs(t)) << "offset " << t;
    EXPECT_NEAR(r->forward.max, std::fabs(t), 1e-6 * std::fabs(t)) << "offset " << t;
    EXPECT_EQ(r->reverse.count, 2000u);
    EXPECT_EQ(r->reverse_unprojected, 0u);
  }
}

// Issue 14: the evaluations are counted against a limit (the mesh's and the
// projections' together), reported, and past it the measure stops with
// kLimitExceeded instead of running as long as a file's sigma demands.
TEST(ExactErrorCsrbf, StopsAtItsCenterTestLimit) {
  const testing_mesh::FittedShape s = testing_mesh::FitSphere();
  ExactErrorOptions o;
  o.mesh_resolution = 32;
  o.reverse_samples = 500;
  auto r = MeasureExactError(s.f, s.points, {s.points, {}, {}}, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->center_tests, 0u);
  EXPECT_LE(r->center_tests, r->max_center_tests);
  MeshOptions mo;
  mo.resolution = 32;
  EXPECT_EQ(r->max_center_tests,
            MeshLimitsFor(mo).center_tests +
                kExactCenterTestsPerPoint * (s.points.size() + o.reverse_samples));
  o.max_center_tests = r->center_tests / 2;
  auto stopped = MeasureExactError(s.f, s.points, {s.points, {}, {}}, o);
  ASSERT_FALSE(stopped.ok());
  EXPECT_EQ(stopped.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(stopped.status().message().find("center tests"), std::string::npos);
}

TEST(ExactErrorCsrbf, FieldOfIsUndefinedOutsideTheSupports) {
  const testing_mesh::FittedShape s = testing_mesh::FitSphere();
  const ScalarField field = FieldOf(s.f);
  double f = 1;
  Vec3 g;
  EXPECT_FALSE(field({0, 0, 0}, &f, &g));  // farther than sigma from every center
  EXPECT_FALSE(field({5, 0, 0}, &f, &g));
  EXPECT_TRUE(field(s.points[0], &f, &g));
}

TEST(ExactError, RejectsBadInput) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Vec3> one_normal = {{0, 0, 1}};
  const std::vector<std::array<uint32_t, 3>> bad = {{0, 1, 2}};
  const ScalarField f = PlanePatch();
  EXPECT_EQ(MeasureExactError(f, {}, {{}, {}, {}}).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(MeasureExactError(f, {}, {p, one_normal, {}}).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(MeasureExactError(f, {}, {p, {}, bad}).status().code(), ErrorCode::kInvalidArgument);
  TriangleMesh m;
  m.vertices = p;
  m.triangles = bad;
  EXPECT_EQ(MeasureExactError(f, m, {p, {}, {}}).status().code(), ErrorCode::kInvalidArgument);
  ExactErrorOptions o;
  o.threads = 0;
  EXPECT_EQ(MeasureExactError(f, {}, {p, {}, {}}, o).status().code(), ErrorCode::kInvalidArgument);
  const std::vector<Vec3> nan_point = {{0, NAN, 0}};
  EXPECT_EQ(MeasureExactError(f, {}, {nan_point, {}, {}}).status().code(),
            ErrorCode::kInvalidArgument);
  const std::vector<Vec3> zero_normals = {{0, 0, 1}, {0, 0, 0}};
  EXPECT_EQ(MeasureExactError(f, {}, {p, zero_normals, {}}).status().code(),
            ErrorCode::kInvalidArgument);
  // More samples than a vector can hold: refused (a 32-bit size_t would
  // truncate the count).
  ExactErrorOptions too_many;
  too_many.reverse_samples = ~uint64_t{0};
  const auto r = MeasureExactError(f, {}, {p, {}, {}}, too_many);
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("reverse_samples"), std::string::npos)
      << r.status().ToString();
}

}  // namespace
}  // namespace csrbf
