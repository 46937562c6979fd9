// A generated stand-in for an adaptively meshed model: a unit sphere with
// fine bumps on one cap, sampled with a vertex density that varies about
// 100:1 between regions, as an artist's or a remesher's adaptive mesh puts
// many vertices where there is detail and few where the surface is plain.
//
//   detail cap (around +z, angular radius ~16 deg, 2% of the area): bumps
//     of amplitude 0.01 and wavelength ~0.16, sampled 100x denser than the
//     plain part (about half of all points);
//   a smooth side cap (around -x, ~6% of the area): 10x denser, no detail;
//   the rest: plain sphere, density 1.
//
// The density changes smoothly (a smoothstep in the angle), so every ratio
// between 1 and 100 occurs. Points: a Fibonacci sphere thinned by a fixed
// hash (SplitMix64) with acceptance probability proportional to the
// density, then lifted onto the bumpy surface; unit normals from central
// differences of the implicit |x| - 1 - h(x / |x|). Deterministic: the same
// points for the same count on every machine with a correctly rounded
// libm (only sin/cos/sqrt are used). Header-only so that tests, benchmarks
// and the tools' builtin: shapes share one definition.
#ifndef CSRBF_TOOLS_COMMON_ADAPTIVE_BLOB_H_
#define CSRBF_TOOLS_COMMON_ADAPTIVE_BLOB_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::shapes {

struct AdaptiveBlob {
  std::vector<Vec3> positions, normals;
};

namespace adaptive_blob_internal {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDetailDensity = 100.0, kSideDensity = 10.0;

inline double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
// 1 inside the cap around unit axis `a` (cosine of the angle above c1),
// 0 outside (below c0), smooth between.
inline double Cap(const Vec3& u, const Vec3& a, double c0, double c1) {
  return SmoothStep(c0, c1, Dot(u, a));
}
inline double DetailMask(const Vec3& u) { return Cap(u, {0, 0, 1}, 0.94, 0.97); }
inline double SideMask(const Vec3& u) { return Cap(u, {-1, 0, 0}, 0.8, 0.9); }

// Radial displacement at unit direction u.
inline double Height(const Vec3& u) {
  constexpr double kAmplitude = 0.01, kFrequency = 40.0;
  return kAmplitude * DetailMask(u) * std::sin(kFrequency * u.x) * std::sin(kFrequency * u.y) *
         std::cos(kFrequency * u.z);
}
// Relative vertex density at unit direction u, in [1, 100].
inline double Density(const Vec3& u) {
  const double detail = DetailMask(u), side = SideMask(u);
  // log-linear blend: every ratio in between occurs on the rims.
  return std::exp(std::log(kDetailDensity) * detail) * std::exp(std::log(kSideDensity) * side);
}
inline double Implicit(const Vec3& x) {
  const double r = Norm(x);
  return r - 1.0 - Height((1.0 / r) * x);
}
inline uint64_t SplitMix64(uint64_t x) {
  uint64_t z = x + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
inline Vec3 Fibonacci(uint64_t i, uint64_t n) {
  const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double g = static_cast<double>(i) * 0.6180339887498949;
  const double phi = 2 * kPi * (g - std::floor(g));
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

}  // namespace adaptive_blob_internal

// About `n` points (within a few percent) of the adaptive blob.
inline AdaptiveBlob MakeAdaptiveBlob(size_t n) {
  using namespace adaptive_blob_internal;
  // Mean density over the sphere, from a fixed Fibonacci estimate, sizes
  // the candidate set so that about n survive the thinning.
  constexpr uint64_t kEstimate = 1 << 16;
  double mean = 0;
  for (uint64_t i = 0; i < kEstimate; ++i) mean += Density(Fibonacci(i, kEstimate));
  mean /= static_cast<double>(kEstimate);
  const double max_density = kDetailDensity * kSideDensity;
  const uint64_t candidates =
      static_cast<uint64_t>(std::ceil(static_cast<double>(n) * max_density / mean));
  AdaptiveBlob b;
  b.positions.reserve(n + n / 8);
  b.normals.reserve(n + n / 8);
  for (uint64_t i = 0; i < candidates; ++i) {
    const Vec3 u = Fibonacci(i, candidates);
    const double draw = static_cast<double>(SplitMix64(i) >> 11) * 0x1.0p-53;  // [0, 1)
    if (!(draw * max_density < Density(u))) continue;
    const Vec3 p = (1.0 + Height(u)) * u;
    constexpr double kStep = 1e-6;
    const Vec3 g{Implicit(p + Vec3{kStep, 0, 0}) - Implicit(p - Vec3{kStep, 0, 0}),
                 Implicit(p + Vec3{0, kStep, 0}) - Implicit(p - Vec3{0, kStep, 0}),
                 Implicit(p + Vec3{0, 0, kStep}) - Implicit(p - Vec3{0, 0, kStep})};
    b.positions.push_back(p);
    b.normals.push_back((1.0 / Norm(g)) * g);
  }
  return b;
}

}  // namespace csrbf::shapes

#endif  // CSRBF_TOOLS_COMMON_ADAPTIVE_BLOB_H_
