#include "csrbf/point_queries.h"

#include <cmath>
#include <limits>
#include <string>

#include "fit/neighbours/kd_tree.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

bool AllFinite(std::span<const Vec3> p) {
  for (const Vec3& v : p) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  }
  return true;
}

Result<std::vector<NearestPoint>> NearestPointsUnguarded(std::span<const Vec3> queries,
                                                         std::span<const Vec3> points) {
  if (points.empty()) return Status(ErrorCode::kInvalidArgument, "NearestPoints: no points");
  if (points.size() > std::numeric_limits<uint32_t>::max()) {
    return Status(ErrorCode::kInvalidArgument,
                  "NearestPoints: " + std::to_string(points.size()) + " points, more than 2^32 - 1");
  }
  if (!AllFinite(queries) || !AllFinite(points)) {
    return Status(ErrorCode::kInvalidArgument, "NearestPoints: a point is not finite");
  }
  const KdTree tree(points);
  std::vector<NearestPoint> out(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    tree.Knn(queries[i], 1, &out[i].index, &out[i].squared_distance);
  }
  return out;
}

}  // namespace

Result<std::vector<NearestPoint>> NearestPoints(std::span<const Vec3> queries,
                                                std::span<const Vec3> points) {
  return GuardApi("NearestPoints", [&] { return NearestPointsUnguarded(queries, points); });
}

}  // namespace csrbf
