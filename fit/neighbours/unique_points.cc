// UniquePointIndices (point_queries.h).
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/point_queries.h"
#include "format/position_order.h"

namespace csrbf {

std::vector<uint32_t> UniquePointIndices(std::span<const Vec3> positions) {
  const std::vector<uint32_t> order = PositionOrder(positions);
  std::vector<uint32_t> keep;
  keep.reserve(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && positions[order[k]] == positions[order[k - 1]]) continue;
    keep.push_back(order[k]);
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace csrbf
