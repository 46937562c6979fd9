// Internal, header-only: point indices sorted by position, the one order the
// library uses to find coincident points (the decoder's neighbour search,
// spec §9.4.1, and the encoder's merge of duplicate centers).
#ifndef CSRBF_FORMAT_POSITION_ORDER_H_
#define CSRBF_FORMAT_POSITION_ORDER_H_

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf {

// Indices of `p` sorted by (x, y, z) and then by index, so that equal
// positions (binary64 ==, so -0 and +0 alike) are adjacent, each run in
// ascending index. NaN coordinates are not allowed.
inline std::vector<uint32_t> PositionOrder(std::span<const Vec3> p) {
  std::vector<uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [p](uint32_t a, uint32_t b) {
    const Vec3 &u = p[a], &v = p[b];
    if (u.x != v.x) return u.x < v.x;
    if (u.y != v.y) return u.y < v.y;
    if (u.z != v.z) return u.z < v.z;
    return a < b;
  });
  return order;
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_POSITION_ORDER_H_
