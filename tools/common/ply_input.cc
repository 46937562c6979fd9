#include "tools/common/ply_input.h"

#include <cmath>
#include <iostream>
#include <string>

#include "csrbf/ply.h"
#include "csrbf/point_queries.h"
#include "tools/common/builtin_shapes.h"

namespace csrbf::tools {
namespace {

// One direction of D1/D2: mean squared error from each point of `from` to its
// nearest point of `to` (D1), and of that error along the nearest point's
// normal (D2).
Status OneWay(std::span<const Vec3> from, std::span<const Vec3> to,
              std::span<const Vec3> to_normals, double* d1, double* d2) {
  CSRBF_ASSIGN_OR_RETURN(const std::vector<NearestPoint> nearest, NearestPoints(from, to));
  double s1 = 0, s2 = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    const uint32_t k = nearest[i].index;
    s1 += nearest[i].squared_distance;
    if (!to_normals.empty()) {
      double e = Dot(from[i] - to[k], to_normals[k]);
      s2 += e * e;
    }
  }
  *d1 = s1 / from.size();
  *d2 = to_normals.empty() ? 0 : s2 / from.size();
  return Status::Ok();
}

double Psnr(double peak, double mse) { return 10 * std::log10(peak * peak / mse); }

}  // namespace

const char* BuiltinShapeNames() {
  static const std::string names = [] {
    std::string s;
    for (const std::string& n : BuiltinShapes()) s += (s.empty() ? "builtin:" : ", builtin:") + n;
    return s;
  }();
  return names.c_str();
}

Result<InputCloud> LoadPointCloudWith(const std::string& spec, const PlyReaders& read) {
  if (spec.rfind("builtin:", 0) == 0) {
    return GenerateShape(spec.substr(8));
  }
  // Errors already name the file; faces are kept as the exact metric's
  // reverse reference.
  PlyReadOptions options;
  options.keep_triangles = true;
  Result<PointCloud> cloud = spec == "-" ? read.stream(std::cin, "standard input", options)
                                         : read.file(spec, options);
  if (!cloud.ok()) return cloud.status();
  InputCloud c;
  c.positions = std::move(cloud->positions);
  c.normals = std::move(cloud->normals);
  c.triangles = std::move(cloud->triangles);
  c.normal_source = std::string(NormalSourceName(cloud->normal_source));
  for (const PlyProperty& p : cloud->extra) c.ignored_properties.push_back(p.name);
  c.description = spec + " (" + std::to_string(c.positions.size()) + " points, " +
                  (c.normals.empty() ? "no normals" : "normals from " + c.normal_source) + ")";
  return c;
}

Result<InputCloud> LoadPointCloudAsGiven(const std::string& spec) {
  return LoadPointCloudWith(spec, {&ReadPlyFileAsGiven, &ReadPlyStreamAsGiven});
}

Result<PointToSurfaceReport> MeasurePointToSurface(std::span<const Vec3> original,
                                                   std::span<const Vec3> decoded,
                                                   std::span<const Vec3> decoded_normals,
                                                   double peak,
                                                   std::span<const Vec3> original_normals) {
  PointToSurfaceReport r;
  if (original.empty() || decoded.empty() || !(peak > 0)) return r;
  double a1, a2, b1, b2;
  CSRBF_RETURN_IF_ERROR(OneWay(original, decoded, decoded_normals, &a1, &a2));
  CSRBF_RETURN_IF_ERROR(OneWay(decoded, original, original_normals, &b1, &b2));
  r.d1_psnr_db = Psnr(peak, std::max(a1, b1));
  r.d2_psnr_db = Psnr(peak, std::max(a2, original_normals.empty() ? 0.0 : b2));
  return r;
}

}  // namespace csrbf::tools
