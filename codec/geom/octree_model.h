// Shared model of the octree set coder (spec §8.3): the octree levels with
// their neighbour links, the counting binary models and the contexts. Encoder
// and decoder build the same node lists in the same order and call the same
// context function, so their models stay identical. Integer only.
//
// Context of the occupancy bit of child j of node P at level d (spec §8.3.3):
// per axis a, a 3-bit state s_a = (T, A, M): T and A tell whether P's level-d
// face neighbours toward and away from child j's side along a are occupied, M
// whether the level-(d+1) cell just below the child along a (a sibling, or a
// child of P's lower neighbour, both already coded) is occupied. The three
// states are sorted (axis symmetry), and combined with k = min(children of P
// coded occupied so far, 2) and j while k = 0. Measured on the bunny at 1k-10k
// points (voxel and eq. 9 subsets): the M bits were worth 0.1-0.2 bits per
// point; unsorted states, edge neighbours at either level, the parent's child
// count and the level diluted the statistics and cost more than they gave.
#ifndef CSRBF_CODEC_GEOM_OCTREE_MODEL_H_
#define CSRBF_CODEC_GEOM_OCTREE_MODEL_H_

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "codec/entropy/range_decoder.h"
#include "csrbf/position_coder.h"

namespace csrbf::geom {

// spec §8.3.4: binary model whose adaptation rate falls with its use count, so
// that rarely used contexts learn fast (the count-driven rate gained 0.3-1.0
// bit per point over the fixed two-rate model of §6.4 at 1k points).
// p is P(bit = 0) scaled by 2^16, n the number of updates capped at 30.
class CountingBitModel {
 public:
  uint32_t p16() const { return p_; }  // in [1, 65535]
  // p moves by the fraction floor(2^16 / (n + 2)) / 2^16 of its distance to
  // the observed bit (a table, not a division, for speed).
  void Update(int bit) {
    const uint32_t rate = kRate[n_];
    if (bit == 0) {
      p_ = static_cast<uint16_t>(p_ + (((65536u - p_) * rate) >> 16));
    } else {
      p_ = static_cast<uint16_t>(p_ - ((p_ * rate) >> 16));
    }
    if (n_ < kMaxCount) ++n_;
  }
  static constexpr int kMaxCount = 30;

 private:
  static constexpr std::array<uint16_t, kMaxCount + 1> kRate = [] {
    std::array<uint16_t, kMaxCount + 1> r{};
    for (size_t n = 0; n < r.size(); ++n) r[n] = static_cast<uint16_t>(65536 / (n + 2));
    return r;
  }();
  uint16_t p_ = 32768;
  uint8_t n_ = 0;
};

// spec §8.3.4: a counting model codes its bit as a §6.4 binary decision with
// the probe probability nearest to its own: probes are §6.4 models driven by
// runs of equal bits (the coder's fast path, no division per bit).
const BinaryModel& ProbeFor(uint32_t p16);
// The probes' p0, indexed by p16 >> 4 (4096 entries; what the coders use).
const uint16_t* ProbeP0Table();

inline int DecodeCountingBit(RangeDecoder& dec, CountingBitModel& m, const uint16_t* probes) {
  const int bit = dec.DecodeBitP0(probes[m.p16() >> 4]);
  m.Update(bit);
  return bit;
}

// One level of the octree (spec §8.3.1) with the links the contexts need.
// Face neighbours are found from the parent's: the neighbour of a child is a
// sibling or a child of the parent's neighbour, so no level needs a hash or a
// dense grid (fast, and memory O(nodes)).
inline constexpr uint32_t kNoNode = 0xFFFFFFFFu;
struct OctreeLevel {
  std::vector<Cell> cells;
  // neighbours[i][2a] / [2a+1]: index of node i's face neighbour at -1 / +1
  // along axis a (x = 0, y = 1, z = 2), kNoNode when not in the level.
  std::vector<std::array<uint32_t, 6>> neighbours;
  // occupancy[i]: bit j set when child j of node i is in the next level (0 for
  // a directly coded node); first_child[i]: index of its first child there.
  std::vector<uint8_t> occupancy;
  std::vector<uint32_t> first_child;
};

// spec §8.3.1: the child index j of cell c at level shift `shift`, the
// child j of cell p, and level 0 (the root, no neighbours).
inline int ChildIndex(const Cell& c, int shift) {
  return static_cast<int>(((c.x >> shift) & 1) << 2 | ((c.y >> shift) & 1) << 1 |
                          ((c.z >> shift) & 1));
}
inline Cell ChildCell(const Cell& p, int j) {
  return {p.x << 1 | ((j >> 2) & 1), p.y << 1 | ((j >> 1) & 1), p.z << 1 | (j & 1)};
}

inline OctreeLevel RootLevel() {
  OctreeLevel root;
  root.cells = {Cell{}};
  root.neighbours.assign(1, {kNoNode, kNoNode, kNoNode, kNoNode, kNoNode, kNoNode});
  return root;
}

// Fills next->neighbours for the nodes of next->cells, which must be the
// children of `level` in order (level.occupancy and first_child complete).
void LinkChildren(const OctreeLevel& level, OctreeLevel* next);

// What the contexts of one node need from its level-d neighbourhood (spec
// §8.3.2 step 1): the face mask (bit 2a: neighbour at -1 along axis a; bit
// 2a+1: at +1) and the occupancy bytes of the three lower neighbours (0 when
// absent). Bit j of an occupancy byte is child j.
struct Neighbourhood {
  uint32_t mask = 0;
  uint8_t lower_occupancy[3] = {0, 0, 0};
};

// The lower neighbours of a node are complete when it is visited.
inline Neighbourhood GetNeighbourhood(const OctreeLevel& level, size_t node) {
  Neighbourhood nb;
  const std::array<uint32_t, 6>& n = level.neighbours[node];
  for (size_t a = 0; a < 3; ++a) {
    if (n[2 * a] != kNoNode) {
      nb.mask |= 1u << (2 * a);
      nb.lower_occupancy[a] = level.occupancy[n[2 * a]];
    }
    if (n[2 * a + 1] != kNoNode) nb.mask |= 1u << (2 * a + 1);
  }
  return nb;
}

// (s_0, s_1, s_2) -> 64 t_0 + 8 t_1 + t_2 with t the states sorted ascending
// (spec §8.3.3): a lookup instead of three data-dependent compare-swaps,
// which mispredicted on every occupancy bit.
inline constexpr std::array<uint16_t, 512> kSortedPattern = [] {
  std::array<uint16_t, 512> t{};
  for (uint32_t i = 0; i < 512; ++i) {
    uint32_t s[3] = {i >> 6, (i >> 3) & 7, i & 7};
    if (s[0] > s[1]) std::swap(s[0], s[1]);
    if (s[1] > s[2]) std::swap(s[1], s[2]);
    if (s[0] > s[1]) std::swap(s[0], s[1]);
    t[i] = static_cast<uint16_t>((s[0] * 8 + s[1]) * 8 + s[2]);
  }
  return t;
}();

class OctreeContexts {
 public:
  static constexpr int kOccupancyContexts = 512 * 3 * 8;
  OctreeContexts() : occupancy_(kOccupancyContexts), direct_(25), probes_(ProbeP0Table()) {}
  const uint16_t* probes() const { return probes_; }
  // Model of child j of a node with neighbourhood `nb`, whose children below j
  // are `own` (bit i = child i, i < j), `so_far` of them occupied.
  CountingBitModel& Occupancy(const Neighbourhood& nb, uint32_t own, int j, int so_far);
  // The "single point, coded directly" flag of an isolated node with
  // `remaining` bits per axis below it (2..24).
  CountingBitModel& Direct(int remaining) {
    return direct_[static_cast<size_t>(remaining)];  // remaining is 2..24: not negative
  }

 private:
  std::vector<CountingBitModel> occupancy_;
  std::vector<CountingBitModel> direct_;
  const uint16_t* probes_;
};

inline CountingBitModel& OctreeContexts::Occupancy(const Neighbourhood& nb, uint32_t own, int j,
                                            int so_far) {
  // spec §8.3.3.
  uint32_t s[3];
  for (uint32_t a = 0; a < 3; ++a) {
    const uint32_t bit = 2 - a;  // child index bit of axis a
    const uint32_t ja = (static_cast<uint32_t>(j) >> bit) & 1u;
    const uint32_t toward = (nb.mask >> (2 * a + ja)) & 1u;
    const uint32_t away = (nb.mask >> (2 * a + 1 - ja)) & 1u;
    // The cell below the child along a: sibling j - 2^bit when j_a = 1, else
    // child j + 2^bit of the lower neighbour.
    const uint32_t below = ja ? (own >> (j - (1 << bit))) & 1u
                              : (uint32_t{nb.lower_occupancy[a]} >> (j + (1 << bit))) & 1u;
    s[a] = (toward * 2 + away) * 2 + below;
  }
  const uint32_t pattern = kSortedPattern[(s[0] * 8 + s[1]) * 8 + s[2]];
  const uint32_t k = so_far < 2 ? static_cast<uint32_t>(so_far) : 2u;
  return occupancy_[(pattern * 3 + k) * 8 + (so_far == 0 ? static_cast<uint32_t>(j) : 0u)];
}

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_OCTREE_MODEL_H_
