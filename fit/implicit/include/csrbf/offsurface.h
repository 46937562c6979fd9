// The off-surface center rebuild shared by encoder and decoder (spec §5.3).
//
// The file never stores the off-surface centers: both sides rebuild them from
// the decoded positions p_i, the decoded unit normals n_i, the header's delta
// and (rule kHalvings) the per-point halvings h_i of the OFFS stream:
//
//   c_j     = p_j                           for j < N
//   c_{N+i} = p_i + s_i * n_i  (per axis)   with s_i = ldexp(delta, -h_i)
//
// Each axis is one binary64 multiply then one add, no FMA, so the rebuild is
// bit-exact everywhere. The encoder-side target value of c_{N+i} is +s_i
// (positive outside); surface centers have target 0.
#ifndef CSRBF_OFFSURFACE_H_
#define CSRBF_OFFSURFACE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Largest halving count h_i (spec §5.3): s_i >= delta / 8.
inline constexpr uint8_t kMaxOffSurfaceHalvings = 3;

// s_i = delta * 2^-h (exact: ldexp only changes the exponent).
double OffSurfaceDistance(double delta, uint8_t halvings);

// p + s * n, one multiply then one add per axis: c_{N+i} for s = s_i.
inline Vec3 OffSurfaceCenter(const Vec3& p, const Vec3& n, double s) {
  return {p.x + s * n.x, p.y + s * n.y, p.z + s * n.z};
}

// Returns the 2N centers above. `halvings` is empty (all h_i = 0, rule
// kUniform) or has one entry per point, each <= kMaxOffSurfaceHalvings.
// kInvalidArgument when the spans' sizes differ, a halving is out of range,
// or delta is not finite and > 0.
Result<std::vector<Vec3>> BuildCenters(std::span<const Vec3> positions,
                                       std::span<const Vec3> normals, double delta,
                                       std::span<const uint8_t> halvings = {});

// The 2N encoder-side targets: 0 for j < N, s_i for N + i. Same argument
// rules as BuildCenters.
Result<std::vector<double>> BuildTargets(size_t point_count, double delta,
                                         std::span<const uint8_t> halvings = {});

}  // namespace csrbf

#endif  // CSRBF_OFFSURFACE_H_
