// The outward score of a point set's normals (orientation.h).
#include "codec/encode/orientation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

namespace csrbf::encode_internal {

double OutwardScore(std::span<const Vec3> points, std::span<const Vec3> normals) {
  const size_t n = std::min(points.size(), normals.size());
  if (n == 0) return 0;
  constexpr int kDirs = kOrientationDirections;
  // Fibonacci sphere: near-uniform directions, the same on every machine.
  std::array<Vec3, kDirs> dirs;
  for (int k = 0; k < kDirs; ++k) {
    const double z = 1 - (2.0 * k + 1) / kDirs;
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    const double golden = 0.6180339887498949 * k;
    const double phi = 2 * 3.14159265358979323846 * (golden - std::floor(golden));
    dirs[static_cast<size_t>(k)] = {rho * std::cos(phi), rho * std::sin(phi), z};
  }
  // Per direction, the m most extreme points as a min-heap on p . d (the
  // root is the least extreme kept, the one a farther point replaces).
  const size_t m = std::min(kOrientationExtremes, n);
  using Entry = std::pair<double, size_t>;  // (p . d, index)
  std::vector<std::vector<Entry>> top(kDirs);
  for (auto& t : top) t.reserve(m);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < kDirs; ++k) {
      std::vector<Entry>& t = top[static_cast<size_t>(k)];
      const double h = Dot(points[i], dirs[static_cast<size_t>(k)]);
      if (t.size() < m) {
        t.emplace_back(h, i);
        std::push_heap(t.begin(), t.end(), std::greater<>());
      } else if (h > t.front().first) {
        std::pop_heap(t.begin(), t.end(), std::greater<>());
        t.back() = {h, i};
        std::push_heap(t.begin(), t.end(), std::greater<>());
      }
    }
  }
  double score = 0;
  for (int k = 0; k < kDirs; ++k) {
    double vote = 0;
    for (const Entry& e : top[static_cast<size_t>(k)]) {
      const Vec3& nv = normals[e.second];
      const double len = Norm(nv);
      if (len > 0) vote += Dot(nv, dirs[static_cast<size_t>(k)]) / len;
    }
    score += vote / static_cast<double>(m);
  }
  return score / kDirs;
}

}  // namespace csrbf::encode_internal
