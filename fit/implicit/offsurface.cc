#include "csrbf/offsurface.h"
#include "format/api_guard.h"

#include <cmath>
#include <string>

namespace csrbf {
namespace {

Status CheckArguments(size_t n, double delta, std::span<const uint8_t> halvings) {
  if (!(std::isfinite(delta) && delta > 0.0)) {
    return Status(ErrorCode::kInvalidArgument, "off-surface delta must be finite and > 0");
  }
  if (!halvings.empty() && halvings.size() != n) {
    return Status(ErrorCode::kInvalidArgument,
                  "halvings has " + std::to_string(halvings.size()) + " entries for " +
                      std::to_string(n) + " points");
  }
  for (size_t i = 0; i < halvings.size(); ++i) {
    if (halvings[i] > kMaxOffSurfaceHalvings) {
      return Status(ErrorCode::kInvalidArgument,
                    "halving count " + std::to_string(halvings[i]) + " of point " +
                        std::to_string(i) + " exceeds 3");
    }
  }
  return Status::Ok();
}

}  // namespace

double OffSurfaceDistance(double delta, uint8_t halvings) {
  return std::ldexp(delta, -static_cast<int>(halvings));
}

// spec §5.3
namespace {

Result<std::vector<Vec3>> BuildCentersUnguarded(std::span<const Vec3> positions,
                                       std::span<const Vec3> normals, double delta,
                                       std::span<const uint8_t> halvings) {
  const size_t n = positions.size();
  if (normals.size() != n) {
    return Status(ErrorCode::kInvalidArgument, "BuildCenters: " + std::to_string(n) +
                                                   " positions but " +
                                                   std::to_string(normals.size()) + " normals");
  }
  CSRBF_RETURN_IF_ERROR(CheckArguments(n, delta, halvings));
  std::vector<Vec3> centers;
  centers.reserve(2 * n);
  centers.insert(centers.end(), positions.begin(), positions.end());
  for (size_t i = 0; i < n; ++i) {
    const double s = OffSurfaceDistance(delta, halvings.empty() ? 0 : halvings[i]);
    centers.push_back(OffSurfaceCenter(positions[i], normals[i], s));
  }
  return centers;
}

}  // namespace

Result<std::vector<Vec3>> BuildCenters(std::span<const Vec3> positions,
                                       std::span<const Vec3> normals, double delta,
                                       std::span<const uint8_t> halvings) {
  return GuardApi("BuildCenters", [&] { return BuildCentersUnguarded(positions, normals, delta, halvings); });
}

namespace {

Result<std::vector<double>> BuildTargetsUnguarded(size_t point_count, double delta,
                                         std::span<const uint8_t> halvings) {
  CSRBF_RETURN_IF_ERROR(CheckArguments(point_count, delta, halvings));
  std::vector<double> targets(2 * point_count, 0.0);
  for (size_t i = 0; i < point_count; ++i) {
    targets[point_count + i] = OffSurfaceDistance(delta, halvings.empty() ? 0 : halvings[i]);
  }
  return targets;
}

}  // namespace

Result<std::vector<double>> BuildTargets(size_t point_count, double delta,
                                         std::span<const uint8_t> halvings) {
  return GuardApi("BuildTargets", [&] { return BuildTargetsUnguarded(point_count, delta, halvings); });
}

}  // namespace csrbf
