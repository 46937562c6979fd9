#include "codec/geom/octree_model.h"

#include <bit>

namespace csrbf::geom {

void NodeSet::Build(const std::vector<Cell>& nodes) {
  size_t cap = 16;
  while (cap < nodes.size() * 2) cap <<= 1;
  slots_.assign(cap, Cell{});
  used_.assign(cap, 0);
  mask_ = cap - 1;
  for (const Cell& c : nodes) {
    uint64_t i = Hash(c.x, c.y, c.z) & mask_;
    while (used_[i]) i = (i + 1) & mask_;
    used_[i] = 1;
    slots_[i] = c;
  }
}

bool NodeSet::Contains(uint32_t x, uint32_t y, uint32_t z) const {
  uint64_t i = Hash(x, y, z) & mask_;
  while (used_[i]) {
    const Cell& c = slots_[i];
    if (c.x == x && c.y == y && c.z == z) return true;
    i = (i + 1) & mask_;
  }
  return false;
}

uint32_t NeighbourMask(const NodeSet& set, const Cell& node, uint32_t size) {
  // spec §8.3.3: the six face neighbours; bit 2a is -axis a, bit 2a+1 is +axis a.
  uint32_t mask = 0;
  if (node.x > 0 && set.Contains(node.x - 1, node.y, node.z)) mask |= 1u << 0;
  if (node.x + 1 < size && set.Contains(node.x + 1, node.y, node.z)) mask |= 1u << 1;
  if (node.y > 0 && set.Contains(node.x, node.y - 1, node.z)) mask |= 1u << 2;
  if (node.y + 1 < size && set.Contains(node.x, node.y + 1, node.z)) mask |= 1u << 3;
  if (node.z > 0 && set.Contains(node.x, node.y, node.z - 1)) mask |= 1u << 4;
  if (node.z + 1 < size && set.Contains(node.x, node.y, node.z + 1)) mask |= 1u << 5;
  return mask;
}

BinaryModel& OctreeContexts::Occupancy(uint32_t mask, int j, int so_far) {
  // Child j touches the face on the + side of an axis whose bit in j is 1.
  const uint32_t toward = ((j >> 2) & 1 ? 2u : 1u) | ((j >> 1) & 1 ? 8u : 4u) | (j & 1 ? 32u : 16u);
  const int f = std::popcount(mask & toward);
  const int g = std::popcount(mask & ~toward & 63u);
  const int known = so_far < 2 ? so_far : 2;
  return occupancy_[((f * 4 + (g < 2 ? g : 2)) * 3 + known) * 8 + (so_far == 0 ? j : 0)];
}

}  // namespace csrbf::geom
