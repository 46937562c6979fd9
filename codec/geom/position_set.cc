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
namespace {

inline int ChildIndex(const Cell& c, int shift) {
  return static_cast<int>(((c.x >> shift) & 1) << 2 | ((c.y >> shift) & 1) << 1 |
                          ((c.z >> shift) & 1));
}
inline Cell ChildCell(const Cell& p, int j) {
  return {p.x << 1 | ((j >> 2) & 1), p.y << 1 | ((j >> 1) & 1), p.z << 1 | (j & 1)};
}

}  // namespace

void EncodeSetPositions(int bits, std::span<const Cell> sorted, RangeEncoder& enc) {
  struct Node {
    Cell c;
    uint32_t begin, end;
  };
  OctreeContexts ctx;
  NodeSet set;
  std::vector<Node> level = {{Cell{}, 0, static_cast<uint32_t>(sorted.size())}}, next;
  std::vector<Cell> keys;
  for (int d = 0; d < bits; ++d) {
    const int remaining = bits - d;  // spec §8.3.1: bits per axis below a level-d node
    keys.clear();
    for (const Node& n : level) keys.push_back(n.c);
    set.Build(keys);
    next.clear();
    for (const Node& n : level) {
      const uint32_t mask = NeighbourMask(set, n.c, 1u << d);
      if (mask == 0 && remaining >= 2) {  // spec §8.3.2: direct coding
        const int single = n.end - n.begin == 1;
        enc.EncodeBit(ctx.Direct(remaining), single);
        if (single) {
          const Cell& c = sorted[n.begin];
          const uint32_t low = (1u << remaining) - 1;
          enc.EncodeBits(c.x & low, remaining);
          enc.EncodeBits(c.y & low, remaining);
          enc.EncodeBits(c.z & low, remaining);
          continue;
        }
      }
      // spec §8.3.3: occupancy, children in Morton order are contiguous.
      const int shift = remaining - 1;
      uint32_t i = n.begin;
      int so_far = 0;
      for (int j = 0; j < 8; ++j) {
        const uint32_t b = i;
        while (i < n.end && ChildIndex(sorted[i], shift) == j) ++i;
        const int occupied = i > b;
        if (!(j == 7 && so_far == 0)) enc.EncodeBit(ctx.Occupancy(mask, j, so_far), occupied);
        if (occupied) {
          ++so_far;
          next.push_back({ChildCell(n.c, j), b, i});
        }
      }
    }
    level.swap(next);
  }
}

Status DecodeSetPositions(int bits, uint32_t count, RangeDecoder& dec, std::vector<Cell>* out) {
  OctreeContexts ctx;
  NodeSet set;
  std::vector<Cell> level = {Cell{}}, next;
  out->clear();
  std::vector<Cell>& direct = *out;  // directly coded cells, then the leaves
  auto corrupt = [&](const std::string& why) {
    return Status(ErrorCode::kCorrupt, "POSN payload: " + why, Status::kNoOffset);
  };
  for (int d = 0; d < bits; ++d) {
    const int remaining = bits - d;
    set.Build(level);
    next.clear();
    for (const Cell& n : level) {
      const uint32_t mask = NeighbourMask(set, n, 1u << d);
      if (mask == 0 && remaining >= 2 && dec.DecodeBit(ctx.Direct(remaining))) {
        Cell c;
        c.x = n.x << remaining | dec.DecodeBits(remaining);
        c.y = n.y << remaining | dec.DecodeBits(remaining);
        c.z = n.z << remaining | dec.DecodeBits(remaining);
        direct.push_back(c);
        if (direct.size() + next.size() > count) break;
        continue;
      }
      int so_far = 0;
      for (int j = 0; j < 8; ++j) {
        const int occupied =
            (j == 7 && so_far == 0) ? 1 : dec.DecodeBit(ctx.Occupancy(mask, j, so_far));
        if (occupied) {
          ++so_far;
          next.push_back(ChildCell(n, j));
        }
      }
      // Every node holds at least one point, so this bounds memory by count.
      if (direct.size() + next.size() > count) break;
    }
    CSRBF_RETURN_IF_ERROR(dec.status());
    if (direct.size() + next.size() > count) {
      return corrupt("octree holds more than point_count = " + std::to_string(count) +
                     " points at level " + std::to_string(d + 1));
    }
    level.swap(next);
  }
  if (direct.size() + level.size() != count) {
    return corrupt("octree holds " + std::to_string(direct.size() + level.size()) +
                   " points, point_count is " + std::to_string(count));
  }
  direct.insert(direct.end(), level.begin(), level.end());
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
