#include "tools/common/ply_input.h"

#include <cmath>
#include <iostream>
#include <string>

#include "csrbf/ply.h"
#include "fit/io/kd_tree.h"

namespace csrbf::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Deterministic low-discrepancy samples (golden-ratio sequences), so the
// built-in models are the same on every machine.
double Frac(double x) { return x - std::floor(x); }

InputCloud Torus(int n) {
  // Ring radius 1, tube radius 0.35; area element proportional to
  // (R + r cos v), sampled by rejection-free inversion along u only.
  const double R = 1.0, r = 0.35;
  InputCloud c;
  for (int i = 0; i < n; ++i) {
    double u = 2 * kPi * Frac(0.5 + i * 0.6180339887498949);
    double v = 2 * kPi * Frac(0.5 + i * 0.7548776662466927);
    // Correct the density: accept proportionally to (R + r cos v) / (R + r).
    if (Frac(i * 0.5698402909980532) > (R + r * std::cos(v)) / (R + r)) continue;
    Vec3 n{std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v)};
    c.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                           r * std::sin(v)});
    c.normals.push_back(n);
  }
  c.normal_source = "analytic";
  c.description = "builtin:torus (R = 1, r = 0.35, " + std::to_string(c.positions.size()) + " points)";
  return c;
}

InputCloud Sphere(int n) {
  InputCloud c;
  for (int i = 0; i < n; ++i) {  // Fibonacci sphere
    double z = 1 - (2.0 * i + 1) / n;
    double rho = std::sqrt(std::max(0.0, 1 - z * z));
    double phi = 2 * kPi * Frac(i * 0.6180339887498949);
    Vec3 p{rho * std::cos(phi), rho * std::sin(phi), z};
    c.positions.push_back(p);
    c.normals.push_back(p);
  }
  c.normal_source = "analytic";
  c.description = "builtin:sphere (radius 1, " + std::to_string(n) + " points)";
  return c;
}

// One direction of D1/D2: mean squared error from each point of `from` to its
// nearest point of `to` (D1), and of that error along the nearest point's
// normal (D2).
void OneWay(std::span<const Vec3> from, std::span<const Vec3> to, std::span<const Vec3> to_normals,
            double* d1, double* d2) {
  KdTree tree(to);
  double s1 = 0, s2 = 0;
  for (const Vec3& p : from) {
    uint32_t k = 0;
    double d = 0;
    tree.Knn(p, 1, &k, &d);
    s1 += d;
    if (!to_normals.empty()) {
      double e = Dot(p - to[k], to_normals[k]);
      s2 += e * e;
    }
  }
  *d1 = s1 / from.size();
  *d2 = to_normals.empty() ? 0 : s2 / from.size();
}

double Psnr(double peak, double mse) { return 10 * std::log10(peak * peak / mse); }

}  // namespace

const char* BuiltinShapeNames() { return "builtin:torus, builtin:sphere"; }

Result<InputCloud> LoadPointCloud(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0) {
    std::string name = spec.substr(8);
    if (name == "torus") return Torus(40000);
    if (name == "sphere") return Sphere(20000);
    return Status(ErrorCode::kInvalidArgument,
                  "unknown built-in shape '" + name + "' (known: " + BuiltinShapeNames() + ")");
  }
  // Errors already name the file; faces are kept as the exact metric's
  // reverse reference.
  PlyReadOptions options;
  options.keep_triangles = true;
  Result<PointCloud> cloud = spec == "-" ? ReadPlyStream(std::cin, "standard input", options)
                                         : ReadPlyFile(spec, options);
  if (!cloud.ok()) return cloud.status();
  if (cloud->normals.size() != cloud->positions.size())
    return Status(ErrorCode::kInvalidArgument, spec + ": no normals could be found or estimated");
  InputCloud c;
  c.positions = std::move(cloud->positions);
  c.normals = std::move(cloud->normals);
  c.triangles = std::move(cloud->triangles);
  c.normal_source = std::string(NormalSourceName(cloud->normal_source));
  for (const PlyProperty& p : cloud->extra) c.ignored_properties.push_back(p.name);
  c.description = spec + " (" + std::to_string(c.positions.size()) + " points, normals from " +
                  c.normal_source + ")";
  return c;
}

PointToSurfaceReport MeasurePointToSurface(std::span<const Vec3> original,
                                           std::span<const Vec3> decoded,
                                           std::span<const Vec3> decoded_normals, double peak,
                                           std::span<const Vec3> original_normals) {
  PointToSurfaceReport r;
  if (original.empty() || decoded.empty() || !(peak > 0)) return r;
  double a1, a2, b1, b2;
  OneWay(original, decoded, decoded_normals, &a1, &a2);
  OneWay(decoded, original, original_normals, &b1, &b2);
  r.d1_psnr_db = Psnr(peak, std::max(a1, b1));
  r.d2_psnr_db = Psnr(peak, std::max(a2, original_normals.empty() ? 0.0 : b2));
  return r;
}

}  // namespace csrbf::tools
