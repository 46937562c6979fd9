#include "fit/solve/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace csrbf {

std::vector<uint32_t> SpatialOrder(std::span<const Vec3> centers, double sigma) {
  const size_t m = centers.size();
  const Vec3 lo = BoundingBox(centers).lo;
  auto spread = [](uint64_t v) {  // 21 bits -> every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::pair<uint64_t, uint32_t>> keys(m);
  for (size_t i = 0; i < m; ++i) {
    uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp(std::floor((centers[i][a] - lo[a]) / sigma), 0.0, 2097151.0);
      code |= spread(static_cast<uint64_t>(q)) << a;
    }
    keys[i] = {code, static_cast<uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<uint32_t> order(m);
  for (size_t k = 0; k < m; ++k) order[k] = keys[k].second;
  return order;
}

}  // namespace csrbf
