#include "tools/common/builtin_shapes.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "csrbf/normals.h"
#include "tools/common/shape_mesh.h"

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

// A mesh shape's cloud: its vertices and triangles with area-weighted face
// normals.
InputCloud FromMesh(std::vector<Vec3> positions, std::vector<std::array<uint32_t, 3>> triangles,
                    const std::string& description) {
  InputCloud c;
  c.positions = std::move(positions);
  c.triangles = std::move(triangles);
  std::vector<uint8_t> missing;
  auto n = FaceNormals(c.positions, c.triangles, &missing);
  c.normals = n.ok() ? std::move(*n) : std::vector<Vec3>(c.positions.size(), Vec3{0, 0, 1});
  for (size_t i = 0; i < c.normals.size(); ++i)
    if (i < missing.size() && missing[i]) c.normals[i] = {0, 0, 1};
  c.normal_source = "faces";
  c.description = description + " (" + std::to_string(c.positions.size()) + " vertices, " +
                  std::to_string(c.triangles.size()) + " triangles)";
  return c;
}

InputCloud FromMesh(const ShapeMeshBuilder& b, const std::string& description) {
  return FromMesh(b.vertices(), b.triangles(), description);
}

// The base spacing h0 that gives about `points` vertices to the surface of
// revolution of `profile` when the spacing is h0 * relative(s): each ring
// holds 2 pi r / h vertices and rings are h apart, so the count is the
// integral of 2 pi r / (h0 relative(s))^2 along the arc.
double BaseSpacing(std::span<const ProfilePoint> profile, bool closed,
                   const std::function<double(double)>& relative, size_t points) {
  double s = 0, sum = 0;
  const size_t n = profile.size();
  for (size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const ProfilePoint& a = profile[i];
    const ProfilePoint& b = profile[(i + 1) % n];
    const double len = std::hypot(b.r - a.r, b.z - a.z);
    const double g = relative(s + 0.5 * len);
    sum += 2 * kPi * 0.5 * (a.r + b.r) * len / (g * g);
    s += len;
  }
  return std::sqrt(sum / double(points));
}

std::vector<ProfilePoint> TorusProfile(double R, double r) {
  std::vector<ProfilePoint> p;
  for (int i = 0; i < 720; ++i) {  // counter-clockwise: outward is away from the tube's axis
    const double v = 2 * kPi * i / 720;
    p.push_back({R + r * std::cos(v), r * std::sin(v)});
  }
  return p;
}

InputCloud Adaptive(size_t points) {
  // A peanut: polar radius 1 + 0.3 cos 2t, from the south pole (t = 0) up.
  std::vector<ProfilePoint> profile;
  for (int i = 0; i <= 2000; ++i) {
    const double t = kPi * i / 2000;
    const double rho = 1 + 0.3 * std::cos(2 * t);
    profile.push_back({rho * std::sin(t), -rho * std::cos(t)});
  }
  profile.front().r = profile.back().r = 0;
  double length = 0;
  for (size_t i = 1; i < profile.size(); ++i)
    length += std::hypot(profile[i].r - profile[i - 1].r, profile[i].z - profile[i - 1].z);
  // Spacing 10x larger at the north pole than at the south pole: 100:1 in
  // vertex density, with rings and ring spacing in step (equilateral-ish).
  auto relative = [length](double s) { return std::pow(10.0, std::clamp(s / length, 0.0, 1.0)); };
  const double h0 = BaseSpacing(profile, false, relative, points);
  ShapeMeshBuilder b;
  b.Revolution(profile, false, [&](double s) { return h0 * relative(s); });
  return FromMesh(b, "builtin:adaptive (peanut, vertex density varying 100:1)");
}

InputCloud Thin(size_t points) {
  // Stem of radius 0.03 from z = -1.2 up to a disc of radius 1 and
  // thickness 0.02, walked from the stem's bottom centre to the disc's top
  // centre.
  const std::vector<ProfilePoint> profile = {
      {0, -1.2}, {0.03, -1.2}, {0.03, -0.01}, {1, -0.01}, {1, 0.01}, {0, 0.01}};
  auto one = [](double) { return 1.0; };
  const double h = BaseSpacing(profile, false, one, points);
  ShapeMeshBuilder b;
  b.Revolution(profile, false, [h](double) { return h; });
  return FromMesh(b, "builtin:thin (disc 0.02 thick on a stem of radius 0.03)");
}

InputCloud Cad(size_t points) {
  // Box [-1, 1]^2 x [-hb, hb], cylinder of radius a on its top face up to
  // z = top. The top face around the cylinder is a grid between the circle
  // and the square along rays from the axis; the rays' end points on the
  // square edges (T) are shared by the side and bottom faces, so all faces
  // join with merged vertices and sharp 90-degree edges.
  const double hb = 0.4, a = 0.5, top = hb + 0.7;
  const double area = 4 - kPi * a * a + 4 + 4 * 2 * (2 * hb) + 2 * kPi * a * (top - hb) + kPi * a * a;
  // The rays crowd vertices near the cylinder (about 1.5x the count of an
  // even spacing): widen the spacing to land near `points`.
  const double h = 1.24 * std::sqrt(area / double(points));
  const int M = std::max(4, int(std::lround(2.0 / h)));  // samples per edge
  std::vector<double> T(M + 1);
  for (int k = 0; k <= M; ++k) T[k] = std::tan(-kPi / 4 + kPi / 2 * k / M);
  for (int k = 0; k <= M / 2; ++k) T[M - k] = -T[k];  // exactly symmetric
  T[0] = -1;
  T[M] = 1;
  auto linspace = [](double lo, double hi, int n) {
    std::vector<double> v(n + 1);
    for (int i = 0; i <= n; ++i) v[i] = lo + (hi - lo) * i / n;
    v[n] = hi;
    return v;
  };
  const std::vector<double> Z = linspace(-hb, hb, std::max(2, int(std::lround(2 * hb / h))));
  const std::vector<double> Zc = linspace(hb, top, std::max(2, int(std::lround((top - hb) / h))));
  // Ray k (0 <= k <= 4M, the last equal to the first): its angle and its end
  // on the square, edge e = k / M in the order x = 1, y = 1, x = -1, y = -1.
  auto boundary = [&](int k) -> Vec3 {
    const int e = (k / M) % 4, i = k % M;
    const double t = T[i];
    switch (e) {
      case 0: return {1, t, hb};
      case 1: return {-t, 1, hb};
      case 2: return {-1, -t, hb};
      default: return {t, -1, hb};
    }
  };
  auto angle = [&](int k) { return -kPi / 4 + kPi / 2 * double(k) / M; };
  ShapeMeshBuilder b;
  auto constant = [](Vec3 n) { return [n](const Vec3&) { return n; }; };
  auto radial = [](const Vec3& p) { return Vec3{p.x, p.y, 0}; };
  std::vector<std::vector<Vec3>> g;
  // Top face of the box around the cylinder.
  const int J = std::max(2, int(std::lround(0.7 / h)));
  g.assign(4 * M + 1, {});
  for (int k = 0; k <= 4 * M; ++k) {
    const Vec3 c{a * std::cos(angle(k)), a * std::sin(angle(k)), hb};
    for (int j = 0; j <= J; ++j) {
      const double s = double(j) / J;
      g[k].push_back(j == 0 ? c : j == J ? boundary(k) : (1 - s) * c + s * boundary(k));
    }
  }
  b.Grid(g, constant({0, 0, 1}));
  // The four sides and the bottom.
  for (int e = 0; e < 4; ++e) {
    g.assign(M + 1, {});
    for (int i = 0; i <= M; ++i)
      for (double z : Z) {
        const Vec3 q = boundary(e * M + i);
        g[i].push_back({q.x, q.y, z});
      }
    const Vec3 n = e == 0 ? Vec3{1, 0, 0} : e == 1 ? Vec3{0, 1, 0} : e == 2 ? Vec3{-1, 0, 0} : Vec3{0, -1, 0};
    b.Grid(g, constant(n));
  }
  g.assign(M + 1, {});
  for (int i = 0; i <= M; ++i)
    for (int j = 0; j <= M; ++j) g[i].push_back({T[i], T[j], -hb});
  b.Grid(g, constant({0, 0, -1}));
  // Cylinder side and its top cap (rings down to the centre).
  g.assign(4 * M + 1, {});
  for (int k = 0; k <= 4 * M; ++k)
    for (double z : Zc) g[k].push_back({a * std::cos(angle(k)), a * std::sin(angle(k)), z});
  b.Grid(g, radial);
  const int Jc = std::max(2, int(std::lround(a / h)));
  g.assign(4 * M + 1, {});
  for (int k = 0; k <= 4 * M; ++k)
    for (int j = 0; j <= Jc; ++j) {
      const double s = 1 - double(j) / Jc;
      g[k].push_back(j == Jc ? Vec3{0, 0, top} : Vec3{s * a * std::cos(angle(k)), s * a * std::sin(angle(k)), top});
    }
  b.Grid(g, constant({0, 0, 1}));
  return FromMesh(b, "builtin:cad (box with a cylinder on top: sharp edges)");
}

// A standard normal deviate from two uniform ones (Box-Muller), portable
// where std::normal_distribution is not specified bit for bit.
double Gaussian(std::mt19937_64& rng) {
  const double u1 = (double(rng() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = double(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

InputCloud TorusMesh(size_t points, double noise_sigma, const Vec3& offset, const std::string& what) {
  const double R = 1.0, r = 0.35;
  const std::vector<ProfilePoint> profile = TorusProfile(R, r);
  auto one = [](double) { return 1.0; };
  const double h = BaseSpacing(profile, true, one, points);
  ShapeMeshBuilder b;
  b.Revolution(profile, true, [h](double) { return h; });
  std::vector<Vec3> v = b.vertices();
  std::mt19937_64 rng(20061);
  for (Vec3& p : v) {
    // Outward normal of the clean torus: from the tube's axis circle to p.
    const double rho = std::hypot(p.x, p.y);
    const Vec3 axis{R * p.x / rho, R * p.y / rho, 0};
    const Vec3 d = p - axis;
    const Vec3 n = (1.0 / Norm(d)) * d;
    if (noise_sigma > 0) p = p + (noise_sigma * Gaussian(rng)) * n;
  }
  InputCloud c = FromMesh(std::move(v), b.triangles(), what);
  for (Vec3& p : c.positions) p = p + offset;  // after the normals: they stay exact
  return c;
}

InputCloud Open(size_t points) {
  const int n = std::max(8, int(std::lround(std::sqrt(double(points)))));
  std::vector<std::vector<Vec3>> g(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      g[i].push_back({x, y, 0.15 * std::sin(3 * x) * std::cos(2 * y)});
    }
  ShapeMeshBuilder b;
  b.Grid(g, [](const Vec3&) { return Vec3{0, 0, 1}; });
  return FromMesh(b, "builtin:open (wavy square sheet with a boundary)");
}

}  // namespace

const std::vector<std::string>& BuiltinShapes() {
  static const std::vector<std::string> names = {"torus", "sphere", "adaptive", "thin",
                                                 "cad",   "noisy",  "open",     "far"};
  return names;
}

Result<InputCloud> GenerateShape(const std::string& name, size_t points) {
  if (points != 0 && (points < 200 || points > 4000000))
    return Status(ErrorCode::kInvalidArgument, "built-in shapes take 200 to 4,000,000 points");
  const size_t n = points ? points : name == "sphere" ? 20000 : 40000;
  if (name == "torus") return Torus(int(n));
  if (name == "sphere") return Sphere(int(n));
  if (name == "adaptive") return Adaptive(n);
  if (name == "thin") return Thin(n);
  if (name == "cad") return Cad(n);
  if (name == "noisy") return TorusMesh(n, 0.004, {0, 0, 0}, "builtin:noisy (torus, normal noise sigma 0.004)");
  if (name == "open") return Open(n);
  if (name == "far") return TorusMesh(n, 0, {1e6, 1e6, 1e6}, "builtin:far (torus moved to 1e6)");
  return Status(ErrorCode::kInvalidArgument,
                "unknown built-in shape '" + name + "' (known: " + BuiltinShapeNames() + ")");
}

}  // namespace csrbf::tools
