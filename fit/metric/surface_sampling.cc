#include "fit/metric/surface_sampling.h"

#include <algorithm>
#include <cmath>

namespace csrbf::metric_internal {

std::vector<Vec3> SampleByArea(const TriangleMesh& mesh, size_t count, uint64_t seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& t = mesh.triangles[k];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    total += 0.5 * Norm(Cross(b - a, c - a));
    cumulative[k] = total;
  }
  std::vector<Vec3> out;
  if (!(total > 0) || !std::isfinite(total) || count == 0) return out;
  out.reserve(count);
  SplitMix64 rng(seed);
  // Systematic sampling along the cumulative area: sample i sits at
  // (i + u0) / count of the total, one random offset u0 for all. Each sample
  // is still uniform by area, but consecutive triangles (neighbours in the
  // mesher's order) get their share of samples almost exactly, which keeps
  // a heavy-tailed figure such as the RMS from varying with the draw.
  const double u0 = rng.Uniform();
  size_t k = 0;
  for (size_t i = 0; i < count; ++i) {
    const double pick = (double(i) + u0) / double(count) * total;
    // The first triangle whose cumulative area exceeds `pick` (a zero-area
    // triangle never does: its cumulative equals its predecessor's).
    while (k + 1 < cumulative.size() && !(cumulative[k] > pick)) ++k;
    const auto& t = mesh.triangles[k];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double s = std::sqrt(rng.Uniform()), v = rng.Uniform();
    out.push_back((1 - s) * a + (s * (1 - v)) * b + (s * v) * c);
  }
  return out;
}

}  // namespace csrbf::metric_internal
