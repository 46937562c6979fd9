// MeasureMesh measures a mesh exactly as MeasureCsrbf measures a decoded
// field: a sheet offset by d from its reference is d away both ways.
#include "tools/bench/surface_quality.h"

#include <gtest/gtest.h>

#include <cmath>

#include "csrbf/psnr.h"

namespace csrbf::bench {
namespace {

TriangleMesh Sheet(int n, double z) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.vertices.push_back({double(i) / (n - 1), double(j) / (n - 1), z});
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const uint32_t a = uint32_t(i * n + j), b = a + 1, c = a + uint32_t(n), d = c + 1;
      m.triangles.push_back({a, c, d});
      m.triangles.push_back({a, d, b});
    }
  return m;
}

TEST(SurfaceQuality, MeshOffsetByDIsDAwayBothWays) {
  const TriangleMesh reference = Sheet(21, 0);
  const TriangleMesh decoded = Sheet(11, 0.001);
  ExactErrorOptions o;
  o.reverse_samples = 2000;
  o.max_forward_points = 0;
  auto q = MeasureMesh(decoded, {reference.vertices, {}, reference.triangles}, o);
  ASSERT_TRUE(q.ok()) << q.status().ToString();
  const double peak = BoundingBoxDiagonal(reference.vertices);
  EXPECT_NEAR(q->exact.forward.rms, 0.001, 1e-12);
  EXPECT_NEAR(q->exact.reverse.rms, 0.001, 1e-12);
  EXPECT_NEAR(q->exact.forward.rms_psnr_db, 20 * std::log10(peak / 0.001), 1e-9);
  EXPECT_EQ(q->exact.forward_unreachable, 0u);
  EXPECT_EQ(q->exact.forward_mesh_only, reference.vertices.size());  // no field: all by the mesh
  EXPECT_EQ(q->topology.components, 1u);
  EXPECT_EQ(q->topology.boundary_edges, 40u);
  EXPECT_TRUE(std::isnan(q->paper_psnr_db));
}

TEST(SurfaceQuality, CorruptFileIsAnError) {
  const uint8_t junk[] = {1, 2, 3, 4};
  const Vec3 p[] = {{0, 0, 0}};
  EXPECT_FALSE(MeasureCsrbf(ByteView(junk, sizeof junk), {p, {}, {}}, {}).ok());
}

}  // namespace
}  // namespace csrbf::bench
