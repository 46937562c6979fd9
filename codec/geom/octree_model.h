// Shared model of the octree set coder (spec §8.3): the per-level node set with
// neighbour lookup, and the binary contexts. Encoder and decoder build the same
// node lists in the same order and call the same context functions, so their
// models stay identical.
//
// Contexts of an occupancy bit of child j of node P at level d (spec §8.3.3):
// - f: how many of P's three level-d face neighbours on child j's sides are
//   occupied (0..3), g: how many of the other three are (0..3, capped at 2);
// - k: how many children of P are already known occupied (0 | 1 | 2+);
// - j itself, but only while k = 0 (where it tells how many children remain).
// 4 * 3 * 3 contexts * 8 slots (1152 models, of which 4*3*(8 + 2) are used).
// Fewer contexts than this learned worse and more (edge/corner neighbours,
// parent single-child flag, j for every k) diluted the statistics: measured on
// the bunny at 1k-10k points. Integer only.
#ifndef CSRBF_CODEC_GEOM_OCTREE_MODEL_H_
#define CSRBF_CODEC_GEOM_OCTREE_MODEL_H_

#include <cstdint>
#include <vector>

#include "codec/entropy/binary_model.h"
#include "csrbf/position_coder.h"

namespace csrbf::geom {

// Open-addressing set of the occupied nodes of one level.
class NodeSet {
 public:
  void Build(const std::vector<Cell>& nodes);
  bool Contains(uint32_t x, uint32_t y, uint32_t z) const;

 private:
  static uint64_t Hash(uint32_t x, uint32_t y, uint32_t z) {
    uint64_t h = x * 0x9E3779B97F4A7C15ull ^ (y + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^
                 (z + 0x8CB92BA72F3D8DD7ull) * 0x94D049BB133111EBull;
    return h ^ (h >> 31);
  }
  std::vector<Cell> slots_;
  std::vector<uint8_t> used_;
  uint64_t mask_ = 0;
};

// Face-neighbour occupancy of `node`: bit 2a is set when the neighbour at -1
// along axis a (x = 0, y = 1, z = 2) is occupied, bit 2a + 1 for +1. `size` =
// 2^d bounds the coordinates at this level (outside counts as empty).
uint32_t NeighbourMask(const NodeSet& set, const Cell& node, uint32_t size);

class OctreeContexts {
 public:
  OctreeContexts() : occupancy_(16 * 3 * 8), direct_(25) {}
  // Context of child j of a node with neighbour mask `mask`, with `so_far`
  // children already occupied.
  BinaryModel& Occupancy(uint32_t mask, int j, int so_far);
  // The "single point, coded directly" flag of an isolated node with
  // `remaining` bits per axis below it (2..24).
  BinaryModel& Direct(int remaining) { return direct_[remaining]; }

 private:
  std::vector<BinaryModel> occupancy_;
  std::vector<BinaryModel> direct_;
};

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_OCTREE_MODEL_H_
