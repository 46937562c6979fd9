// Normals from a mesh's faces (normals.h): pure geometry, decoder side
// (module csrbf_ply), for the PLY reader and for any point set with faces.
#include <cmath>
#include <string>

#include "csrbf/normals.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Result<std::vector<Vec3>> FaceNormalsUnguarded(std::span<const Vec3> positions,
                                      std::span<const std::array<uint32_t, 3>> triangles,
                                      std::vector<uint8_t>* missing) {
  std::vector<Vec3> acc(positions.size(), Vec3{0, 0, 0});
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    if (tri[0] >= positions.size() || tri[1] >= positions.size() || tri[2] >= positions.size()) {
      return Status(ErrorCode::kInvalidArgument,
                    "FaceNormals: triangle " + std::to_string(t) + " has an index out of range");
    }
    const Vec3& a = positions[tri[0]];
    const Vec3 n = Cross(positions[tri[1]] - a, positions[tri[2]] - a);  // |n| = 2 area
    for (uint32_t v : tri) acc[v] = acc[v] + n;
  }
  if (missing) missing->assign(positions.size(), 0);
  for (size_t v = 0; v < acc.size(); ++v) {
    const double len = Norm(acc[v]);
    if (len > 0 && std::isfinite(len)) {
      acc[v] = (1.0 / len) * acc[v];
    } else {
      acc[v] = {0, 0, 0};
      if (missing) (*missing)[v] = 1;
    }
  }
  return acc;
}

}  // namespace

Result<std::vector<Vec3>> FaceNormals(std::span<const Vec3> positions,
                                      std::span<const std::array<uint32_t, 3>> triangles,
                                      std::vector<uint8_t>* missing) {
  return GuardApi("FaceNormals", [&] { return FaceNormalsUnguarded(positions, triangles, missing); });
}

double SignedVolume(std::span<const Vec3> positions,
                    std::span<const std::array<uint32_t, 3>> triangles) {
  // Relative to the first vertex of the first triangle: the same volume, with
  // less cancellation for models far from the origin.
  if (triangles.empty() || positions.empty()) return 0.0;
  const Vec3 o = positions[0];
  double v = 0;
  for (const auto& t : triangles) {
    if (t[0] >= positions.size() || t[1] >= positions.size() || t[2] >= positions.size()) continue;
    v += Dot(positions[t[0]] - o, Cross(positions[t[1]] - o, positions[t[2]] - o));
  }
  return v / 6.0;
}

}  // namespace csrbf
