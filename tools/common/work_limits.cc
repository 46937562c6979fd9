#include "tools/common/work_limits.h"

#include <algorithm>
#include <string>

namespace csrbf::tools {

uint64_t ScaledLimit(uint64_t limit, uint64_t factor, uint64_t cap) {
  if (factor == 0) factor = 1;
  return limit > cap / factor ? cap : std::min(cap, limit * factor);
}

MeshOptions ScaledMeshOptions(int resolution, uint64_t factor) {
  MeshOptions mo;
  mo.resolution = resolution;
  const MeshLimits limits = MeshLimitsFor(mo);
  mo.max_cells = ScaledLimit(limits.cells, factor, kMaxMeshCells);
  mo.max_triangles = ScaledLimit(limits.triangles, factor, kMaxMeshTriangles);
  mo.max_center_tests = ScaledLimit(limits.center_tests, factor, kMaxMeshCenterTests);
  return mo;
}

uint64_t ScaledEvaluationLimit(size_t queries, uint64_t factor) {
  return ScaledLimit(kDefaultCenterTestsPerQuery * std::max<uint64_t>(queries, 1), factor);
}

RenderOptions ScaledRenderOptions(size_t triangles, uint64_t factor) {
  RenderOptions ro;
  ro.max_pixel_tests = ScaledLimit(DefaultRenderPixelTests(ro, triangles), factor);
  return ro;
}

ExactErrorOptions ScaledExactErrorOptions(size_t reference_points, uint64_t factor) {
  ExactErrorOptions o;
  MeshOptions mo;
  mo.resolution = o.mesh_resolution;
  const uint64_t points = std::min<uint64_t>(reference_points, o.max_forward_points);
  o.max_center_tests =
      ScaledLimit(MeshLimitsFor(mo).center_tests +
                      kExactCenterTestsPerPoint * (points + o.reverse_samples),
                  factor, kMaxMeshCenterTests);
  return o;
}

Status WithWorkLimitHint(const Status& s, uint64_t factor) {
  if (s.code() != ErrorCode::kLimitExceeded) return s;
  return Status(s.code(),
                s.message() + " [the tool's limits are the defaults times --work-limit, now " +
                    std::to_string(factor) + "; a larger factor allows more work]",
                s.offset());
}

}  // namespace csrbf::tools
