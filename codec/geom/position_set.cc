// spec §8.3: the set scheme. Breadth-first octree over the 2^V grid; level d
// holds the occupied nodes with d bits per axis, in Morton order. Each node
// either is coded directly (isolated and holding one point) or codes its
// 8-bit child occupancy, child 0 to 7, with the contexts of octree_model.h.
// The decoded order is ascending Morton order of the cells (spec §8.1).
#include <algorithm>
#include <string>

#include "codec/geom/octree_model.h"
#include "codec/geom/position_schemes.h"

namespace csrbf::geom {

Status DecodeSetPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out) {
  OctreeContexts ctx;
  OctreeLevel level = RootLevel(), next;
  out->clear();
  std::vector<Cell>& direct = *out;  // directly coded cells, then the leaves
  auto corrupt = [&](const std::string& why) {
    return Status(ErrorCode::kCorrupt, "POSN payload: " + why, Status::kNoOffset);
  };
  for (int d = 0; d < bits; ++d) {
    const int remaining = bits - d;
    const size_t size = level.cells.size();
    level.occupancy.assign(size, 0);
    level.first_child.assign(size, 0);
    next.cells.clear();
    for (size_t n = 0; n < size; ++n) {
      const Cell& node = level.cells[n];
      const Neighbourhood nb = GetNeighbourhood(level, n);
      if (nb.mask == 0 && remaining >= 2 && DecodeCountingBit(dec, ctx.Direct(remaining), ctx.probes())) {
        Cell c;
        c.x = node.x << remaining | dec.DecodeBits(remaining);
        c.y = node.y << remaining | dec.DecodeBits(remaining);
        c.z = node.z << remaining | dec.DecodeBits(remaining);
        direct.push_back(c);
        if (direct.size() + next.cells.size() > count) break;
        continue;
      }
      level.first_child[n] = static_cast<uint32_t>(next.cells.size());
      uint32_t occ = 0;
      int so_far = 0;
      for (int j = 0; j < 8; ++j) {
        const int occupied = (j == 7 && so_far == 0)
                                 ? 1
                                 : DecodeCountingBit(dec, ctx.Occupancy(nb, occ, j, so_far), ctx.probes());
        if (occupied) {
          occ |= 1u << j;
          ++so_far;
          next.cells.push_back(ChildCell(node, j));
        }
      }
      level.occupancy[n] = static_cast<uint8_t>(occ);
      // Every node holds at least one point, so this bounds memory by count.
      if (direct.size() + next.cells.size() > count) break;
    }
    CSRBF_RETURN_IF_ERROR(dec.status());
    if (direct.size() + next.cells.size() > count) {
      return corrupt("octree holds more than point_count = " + std::to_string(count) +
                     " points at level " + std::to_string(d + 1));
    }
    LinkChildren(level, &next);
    std::swap(level, next);
  }
  if (direct.size() + level.cells.size() != count) {
    return corrupt("octree holds " + std::to_string(direct.size() + level.cells.size()) +
                   " points, point_count is " + std::to_string(count));
  }
  direct.insert(direct.end(), level.cells.begin(), level.cells.end());
  if (bits <= 21) {
    // Same order as MortonLess, through 63-bit interleaved keys (faster).
    std::vector<std::pair<uint64_t, Cell>> keyed(direct.size());
    for (size_t k = 0; k < direct.size(); ++k) {
      const Cell& c = direct[k];
      uint64_t key = 0;
      for (int b = bits - 1; b >= 0; --b) {
        key = key << 3 | uint64_t((c.x >> b) & 1) << 2 | uint64_t((c.y >> b) & 1) << 1 |
              uint64_t((c.z >> b) & 1);
      }
      keyed[k] = {key, c};
    }
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t k = 0; k < direct.size(); ++k) direct[k] = keyed[k].second;
  } else {
    std::sort(direct.begin(), direct.end(), MortonLess);
  }
  return Status::Ok();
}

}  // namespace csrbf::geom
