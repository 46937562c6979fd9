// ExtractMesh on CSRBF fits with known answers: topology (closed, manifold,
// Euler characteristic), geometry (distance to the analytic surface),
// orientation (outward, agreeing with grad f), and the hostile-input bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "csrbf/mesh.h"
#include "tests/mesh/shapes_fit.h"

namespace csrbf {
namespace {

using testing_mesh::FitSphere;
using testing_mesh::FitTorus;

const testing_mesh::FittedShape& Sphere() {
  static const auto* s = new testing_mesh::FittedShape(FitSphere());
  return *s;
}

TEST(ExtractMesh, SphereIsAClosedOrientedGenusZeroSurface) {
  const auto& s = Sphere();
  for (int resolution : {16, 48}) {
    MeshOptions o;
    o.resolution = resolution;
    auto mesh = ExtractMesh(s.f, s.points, o);
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    auto t = AnalyzeMesh(*mesh);
    ASSERT_TRUE(t.ok());
    EXPECT_TRUE(t->closed_manifold()) << "boundary " << t->boundary_edges << " nonmanifold "
                                      << t->nonmanifold_edges << " misoriented "
                                      << t->misoriented_edges;
    EXPECT_EQ(t->components, 1u);
    EXPECT_EQ(t->euler_characteristic, 2);
    EXPECT_EQ(t->unreferenced_vertices, 0u);
    ASSERT_EQ(mesh->normals.size(), mesh->vertices.size());
    double worst = 0, worst_normal = 1;
    for (size_t i = 0; i < mesh->vertices.size(); ++i) {
      const Vec3& v = mesh->vertices[i];
      worst = std::max(worst, std::fabs(Norm(v) - 1));
      worst_normal = std::min(worst_normal, Dot(mesh->normals[i], (1 / Norm(v)) * v));
      EXPECT_NEAR(Norm(mesh->normals[i]), 1, 1e-12);
      // Vertices are on the zero set (root-found along the edges), up to the
      // 1/1000-cell clamp at the edge ends (|grad f| is about 1 here).
      EXPECT_LT(std::fabs(s.f.Value(v)), 3e-3 * 2.0 / resolution);
    }
    EXPECT_LT(worst, 0.01) << "resolution " << resolution;
    EXPECT_GT(worst_normal, 0.95) << "resolution " << resolution;
    // Outward winding: every face normal points away from the center and
    // agrees with grad f at its vertices.
    size_t inward = 0, against_gradient = 0;
    for (const auto& tri : mesh->triangles) {
      const Vec3 &a = mesh->vertices[tri[0]], &b = mesh->vertices[tri[1]],
                 &c = mesh->vertices[tri[2]];
      Vec3 n = Cross(b - a, c - a);
      if (Dot(n, a + b + c) <= 0) ++inward;
      if (Dot(n, mesh->normals[tri[0]] + mesh->normals[tri[1]] + mesh->normals[tri[2]]) <= 0)
        ++against_gradient;
    }
    EXPECT_EQ(inward, 0u);
    EXPECT_EQ(against_gradient, 0u);
  }
}

TEST(ExtractMesh, TorusHasEulerCharacteristicZero) {
  auto torus = FitTorus();
  MeshOptions o;
  o.resolution = 48;
  auto mesh = ExtractMesh(torus.f, torus.points, o);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  auto t = AnalyzeMesh(*mesh);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->closed_manifold());
  EXPECT_EQ(t->components, 1u);
  EXPECT_EQ(t->euler_characteristic, 0);
  for (const Vec3& v : mesh->vertices) {
    double ring = std::hypot(v.x, v.y) - 1;
    EXPECT_NEAR(std::hypot(ring, v.z), 0.4, 0.01);
  }
}

TEST(ExtractMesh, LinearInterpolationIsAlsoClosedButLessAccurate) {
  const auto& s = Sphere();
  MeshOptions o;
  o.resolution = 16;
  o.refine_vertices = false;
  o.compute_normals = false;
  auto mesh = ExtractMesh(s.f, s.points, o);
  ASSERT_TRUE(mesh.ok());
  EXPECT_TRUE(mesh->normals.empty());
  auto t = AnalyzeMesh(*mesh);
  EXPECT_TRUE(t->closed_manifold());
  EXPECT_EQ(t->euler_characteristic, 2);
  double worst = 0;
  for (const Vec3& v : mesh->vertices) worst = std::max(worst, std::fabs(Norm(v) - 1));
  EXPECT_LT(worst, 0.05);
}

TEST(ExtractMesh, IsDeterministic) {
  const auto& s = Sphere();
  MeshOptions o;
  o.resolution = 24;
  auto a = ExtractMesh(s.f, s.points, o), b = ExtractMesh(s.f, s.points, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->vertices, b->vertices);
  EXPECT_EQ(a->triangles, b->triangles);
}

TEST(ExtractMesh, EmptyWhenThereIsNoSurface) {
  // No centers at all.
  auto empty = Implicit::Create(Kernel::kC2, 1.0, {}, std::vector<double>{});
  ASSERT_TRUE(empty.ok());
  auto m = ExtractMesh(*empty, {}, {});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->triangles.empty());
  // f = 0 everywhere (zero coefficients): no support anywhere is outside,
  // never a zero crossing.
  auto zero = Implicit::Create(Kernel::kC2, 0.5, {{0, 0, 0}, {1, 0, 0}}, std::vector<double>{0, 0});
  ASSERT_TRUE(zero.ok());
  m = ExtractMesh(*zero, {}, {});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->triangles.empty());
  // Points far from every center.
  const auto& s = Sphere();
  std::vector<Vec3> far = {{50, 50, 50}, {51, 50, 50}};
  m = ExtractMesh(s.f, far, {});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->triangles.empty());
}

TEST(ExtractMesh, InsideBeyondSigmaIsNotWrapped) {
  // A single negative bump: f < 0 within sigma of the origin, no support
  // beyond. The support's edge is not the surface: nothing is meshed.
  auto bump = Implicit::Create(Kernel::kC2, 0.5, {{0, 0, 0}}, std::vector<double>{-1});
  ASSERT_TRUE(bump.ok());
  std::vector<Vec3> pts = {{0, 0, 0}, {0.4, 0, 0}};
  auto m = ExtractMesh(*bump, pts, {});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->triangles.empty());
}

TEST(ExtractMesh, SheetsWhereTheSupportFadesAreNotMeshed) {
  // A negative bump at the origin and a weak positive one at x = 0.9 whose
  // supports just overlap: f changes sign near x = 0.47, where only the two
  // kernels' last tails reach (support weight about 2e-3). That zero is an
  // artefact of the tails, not data: meshed at min_support_weight 0, not by
  // default.
  auto f = Implicit::Create(Kernel::kC2, 0.5, {{0, 0, 0}, {0.9, 0, 0}},
                            std::vector<double>{-1, 0.01});
  ASSERT_TRUE(f.ok());
  // Seeds at the crossing, and at the corners of a box around both
  // supports so that the grid's outer layer (forced outside) is far away.
  std::vector<Vec3> seeds = {{0.47, 0, 0}, {-0.6, -0.6, -0.6}, {1.5, 0.6, 0.6}};
  MeshOptions all;
  all.min_support_weight = 0;
  auto fringe = ExtractMesh(*f, seeds, all);
  ASSERT_TRUE(fringe.ok());
  ASSERT_FALSE(fringe->triangles.empty());
  for (const Vec3& v : fringe->vertices) {
    double w;
    (void)f->ValueAndSupportWeight(v, &w);
    // In the lens where both supports meet.
    EXPECT_LT(w, 0.01);
    EXPECT_GT(v.x, 0.4);
    EXPECT_LT(v.x, 0.5);
  }
  auto by_default = ExtractMesh(*f, seeds, {});
  ASSERT_TRUE(by_default.ok());
  EXPECT_TRUE(by_default->triangles.empty());
}

TEST(ExtractMesh, WellSupportedSurfacesAreUntouchedByTheSupportWeight) {
  // Every grid point near a fitted sphere or torus has a support weight far
  // above 1, so the default mesh is the mesh of every supported point.
  const testing_mesh::FittedShape torus = FitTorus();
  for (const auto* shape : {&Sphere(), &torus}) {
    MeshOptions all, by_default;
    all.resolution = by_default.resolution = 48;
    all.min_support_weight = 0;
    auto a = ExtractMesh(shape->f, shape->points, all);
    auto b = ExtractMesh(shape->f, shape->points, by_default);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->triangles, b->triangles);
    EXPECT_EQ(a->vertices.size(), b->vertices.size());
  }
}

// The distance from x to the nearest of `points`, and that point's distance
// to its k-th nearest other point (brute force, the gate's spacing).
struct NearestAndSpacing {
  double distance, spacing;
};
NearestAndSpacing Nearest(const std::vector<Vec3>& points, const Vec3& x, int k) {
  size_t best = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if (Norm(points[i] - x) < Norm(points[best] - x)) best = i;
  std::vector<double> d;
  for (size_t j = 0; j < points.size(); ++j)
    if (j != best) d.push_back(Norm(points[j] - points[best]));
  std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
  return {Norm(points[best] - x), d[size_t(k - 1)]};
}

TEST(ExtractMesh, CoverageGateCutsAnOpenPatchsInventedBackAndRim) {
  // A flat square patch, points 0.1 apart on [-1, 1]^2, normals +z. Its
  // zero set is a closed pillow: the patch, a rim a little past its edges
  // and a back sheet about 0.12 below it, where there is no data. A gate of
  // half a spacing (the 4th neighbour, 0.141 here) keeps only surface near
  // the points: the back and the rim go, every data point keeps its
  // surface, and every kept triangle's centroid is within the gate.
  std::vector<Vec3> p, n;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) p.push_back({0.1 * i, 0.1 * j, 0}), n.push_back({0, 0, 1});
  const testing_mesh::FittedShape patch = testing_mesh::Fit(p, n, 0.5, 0.05);
  MeshOptions ungated, gated;
  ungated.resolution = gated.resolution = 48;
  ungated.refine_vertices = gated.refine_vertices = false;
  gated.coverage_radius = 0.5;
  auto a = ExtractMesh(patch.f, patch.points, ungated);
  auto b = ExtractMesh(patch.f, patch.points, gated);
  ASSERT_TRUE(a.ok() && b.ok());
  auto lowest = [](const TriangleMesh& m) {
    double z = 0;
    for (const Vec3& v : m.vertices) z = std::min(z, v.z);
    return z;
  };
  auto reach = [](const TriangleMesh& m) {
    double r = 0;
    for (const Vec3& v : m.vertices) r = std::max({r, std::fabs(v.x), std::fabs(v.y)});
    return r;
  };
  // The largest spacing is a corner's (its 4th neighbour is 0.2 away); a
  // triangle spans at most a cell.
  const double cell = 2.0 / 48, bound = gated.coverage_radius * 0.2 + cell;
  EXPECT_LT(lowest(*a), -0.1);
  EXPECT_GT(reach(*a), 1.1);
  EXPECT_GT(lowest(*b), -bound);
  EXPECT_LT(reach(*b), 1 + bound);
  for (const auto& t : b->triangles) {
    const Vec3 c = (1.0 / 3) * (b->vertices[t[0]] + b->vertices[t[1]] + b->vertices[t[2]]);
    const NearestAndSpacing ns = Nearest(patch.points, c, gated.coverage_neighbour);
    EXPECT_LE(ns.distance, gated.coverage_radius * ns.spacing + 1e-12);
  }
  for (const Vec3& q : patch.points) {
    double nearest = HUGE_VAL;
    for (const Vec3& v : b->vertices) nearest = std::min(nearest, Norm(v - q));
    EXPECT_LT(nearest, cell);
  }
  auto topology = AnalyzeMesh(*b);
  ASSERT_TRUE(topology.ok());
  EXPECT_GT(topology->boundary_edges, 0u);  // open where it was cut
  EXPECT_EQ(topology->nonmanifold_edges, 0u);
  EXPECT_EQ(topology->unreferenced_vertices, 0u);
}

TEST(ExtractMesh, CoverageGateKeepsAClosedSurfaceClosed) {
  // On a well-sampled closed surface every triangle lies within a spacing
  // of a data point: the gated mesh is the ungated one (a larger radius
  // keeps at least as much).
  for (double radius : {1.0}) {
    MeshOptions ungated, gated;
    ungated.resolution = gated.resolution = 40;
    ungated.refine_vertices = gated.refine_vertices = false;
    gated.coverage_radius = radius;
    auto a = ExtractMesh(Sphere().f, Sphere().points, ungated);
    auto b = ExtractMesh(Sphere().f, Sphere().points, gated);
    ASSERT_TRUE(a.ok() && b.ok());
    auto topology = AnalyzeMesh(*b);
    ASSERT_TRUE(topology.ok());
    EXPECT_TRUE(topology->closed_manifold()) << radius;
    EXPECT_EQ(topology->components, 1u);
    EXPECT_EQ(a->triangles, b->triangles) << radius;
  }
}

TEST(ExtractMesh, RejectsBadOptionsAndBoundsWork) {
  const auto& s = Sphere();
  MeshOptions o;
  o.resolution = kMinMeshResolution - 1;
  EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument);
  o.resolution = kMaxMeshResolution + 1;
  EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument);
  o.resolution = 32;
  o.max_cells = kMaxMeshCells + 1;
  EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument);
  o.max_cells = 500;
  EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kLimitExceeded);
  o.max_cells = uint64_t{1} << 20;
  o.max_triangles = 100;
  EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kLimitExceeded);
  o = MeshOptions{};
  for (double w : {-1.0, std::nan(""), HUGE_VAL}) {
    o.min_support_weight = w;
    EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument) << w;
  }
  o = MeshOptions{};
  for (double c : {-1.0, std::nan(""), HUGE_VAL}) {
    o.coverage_radius = c;
    EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument) << c;
  }
  o = MeshOptions{};
  o.coverage_radius = 1;
  for (int k : {0, 33}) {
    o.coverage_neighbour = k;
    EXPECT_EQ(ExtractMesh(s.f, s.points, o).status().code(), ErrorCode::kInvalidArgument) << k;
  }
  std::vector<Vec3> bad = {{0, 0, std::nan("")}};
  EXPECT_EQ(ExtractMesh(s.f, bad, {}).status().code(), ErrorCode::kInvalidArgument);
}

// The default limits follow the resolution (issue 14): R^2 times the
// per-square constants, capped; explicit limits win; the work is reported.
TEST(ExtractMesh, DefaultLimitsFollowTheResolution) {
  for (int r : {8, 128, 2048}) {
    MeshOptions o;
    o.resolution = r;
    const MeshLimits l = MeshLimitsFor(o);
    const uint64_t r2 = uint64_t(r) * uint64_t(r);
    EXPECT_EQ(l.cells, std::min(kMaxMeshCells, kMeshCellsPerSquare * r2));
    EXPECT_EQ(l.triangles, std::min(kMaxMeshTriangles, kMeshTrianglesPerSquare * r2));
    EXPECT_EQ(l.center_tests, std::min(kMaxMeshCenterTests, kMeshCenterTestsPerSquare * r2));
  }
  MeshOptions o;
  o.max_triangles = 7;
  EXPECT_EQ(MeshLimitsFor(o).triangles, 7u);
  const auto& s = Sphere();
  o.resolution = 32;
  o.max_triangles = 0;
  MeshWork work;
  auto m = ExtractMesh(s.f, s.points, o, &work);
  ASSERT_TRUE(m.ok());
  EXPECT_GT(work.cells, 0u);
  EXPECT_GE(work.evaluations, m->vertices.size());
  EXPECT_GE(work.center_tests, work.evaluations);
  o.max_center_tests = work.center_tests / 2;
  auto stopped = ExtractMesh(s.f, s.points, o, &work);
  ASSERT_FALSE(stopped.ok());
  EXPECT_EQ(stopped.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(stopped.status().message().find("max_center_tests"), std::string::npos);
  EXPECT_LE(work.center_tests, o.max_center_tests + s.f.size());
}

TEST(ExtractMesh, UsesCentersWhenNoPointsAreGiven) {
  const auto& s = Sphere();
  MeshOptions o;
  o.resolution = 16;
  auto m = ExtractMesh(s.f, {}, o);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(AnalyzeMesh(*m)->euler_characteristic, 2);
}

}  // namespace
}  // namespace csrbf
