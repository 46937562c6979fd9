// Area-uniform random points on a triangle mesh (decoder side, module
// csrbf_metric; internal header).
//
// Samples take triangles by area, systematically: sample i lands in the
// triangle whose share of the cumulative area holds (i + u0) / count, one
// random u0 for all (so every sample is uniform by area, and each triangle
// gets area_k / total * count samples, give or take one); then a point
// uniform in that triangle: with u, v uniform in
// [0, 1), s = sqrt(u), the point (1 - s) a + s (1 - v) b + s v c. Random
// numbers come from SplitMix64 and doubles take its top 53 bits, so the
// samples are the same on every platform and compiler for a given seed.
#ifndef CSRBF_FIT_METRIC_SURFACE_SAMPLING_H_
#define CSRBF_FIT_METRIC_SURFACE_SAMPLING_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "csrbf/mesh.h"
#include "csrbf/vec3.h"

namespace csrbf::metric_internal {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double Uniform() { return double(Next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t state_;
};

// `count` samples (none when the mesh has no area). Triangle indices must be
// in range (the caller checks).
std::vector<Vec3> SampleByArea(const TriangleMesh& mesh, size_t count, uint64_t seed);

}  // namespace csrbf::metric_internal

#endif  // CSRBF_FIT_METRIC_SURFACE_SAMPLING_H_
