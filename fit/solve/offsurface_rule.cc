// Encoder-side choices of the off-surface distance (algorithms.md §4): delta0
// and Carr's per-point halvings, computed on the decoded geometry so the file
// describes exactly the centers the encoder fitted.
#include <algorithm>
#include <cmath>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/offsurface.h"
#include "fit/neighbours/kd_tree.h"

namespace csrbf {

double MeanKthNeighborDistance(std::span<const Vec3> positions, int k) {
  if (positions.size() < 2 || k < 1) return 0.0;
  const size_t kk = std::min<size_t>(static_cast<size_t>(k) + 1, positions.size());
  KdTree tree(positions);
  std::vector<uint32_t> idx(kk);
  std::vector<double> d2(kk);
  double sum = 0;
  for (const Vec3& p : positions) {
    const size_t found = tree.Knn(p, kk, idx.data(), d2.data());
    // Entry 0 is the point itself (distance 0), or a duplicate of it.
    sum += found ? std::sqrt(d2[found - 1]) : 0.0;
  }
  return sum / static_cast<double>(positions.size());
}

double MeanNearestNeighborDistance(std::span<const Vec3> positions) {
  return MeanKthNeighborDistance(positions, 1);
}

double DefaultDelta(std::span<const Vec3> positions, double sigma) {
  const double h = MeanNearestNeighborDistance(positions);
  if (!(h > 0)) return 0.5 * sigma;
  return std::min(0.5 * h, 0.5 * sigma);
}

std::vector<uint8_t> ChooseHalvings(std::span<const Vec3> positions,
                                    std::span<const Vec3> normals, double delta) {
  const size_t n = positions.size();
  std::vector<uint8_t> h(n, 0);
  if (normals.size() != n || !(delta > 0)) return h;
  KdTree tree(positions);
  uint32_t idx[1];
  double d2[1];
  for (size_t i = 0; i < n; ++i) {
    uint8_t level = 0;
    for (; level <= kMaxOffSurfaceHalvings; ++level) {
      const Vec3& p = positions[i];
      const Vec3 c = OffSurfaceCenter(p, normals[i], OffSurfaceDistance(delta, level));
      if (tree.Knn(c, 1, idx, d2) == 0) break;
      const double own = SquaredDistance(c, p);
      // Strictly nearer only: a tie keeps the point (its own is as near).
      if (idx[0] == i || !(SquaredDistance(c, positions[idx[0]]) < own)) break;
    }
    h[i] = std::min<uint8_t>(level, kMaxOffSurfaceHalvings);
  }
  return h;
}

}  // namespace csrbf
