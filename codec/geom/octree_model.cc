#include "codec/geom/octree_model.h"

#include <array>
#include <bit>
#include <utility>

namespace csrbf::geom {
namespace {

// popcount of a byte (the build targets CPUs without a popcount instruction).
constexpr std::array<uint8_t, 256> kBitsSet = [] {
  std::array<uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) t[i] = static_cast<uint8_t>(std::popcount(i));
  return t;
}();

// spec §8.3.4: probe table. Candidates: the §6.4 model after m updates with
// bit 0, and after m updates with bit 1 (m = 0, 1, ... until p0 stops moving).
// Entry t (t = p16 >> 4) is the candidate whose p0 is nearest to 8 t + 4, the
// smaller p0 on a tie.
struct ProbeTable {
  std::array<BinaryModel, 4096> probe;
  std::array<uint16_t, 4096> p0;
  ProbeTable() {
    std::vector<BinaryModel> candidates;
    for (int bit = 0; bit < 2; ++bit) {
      BinaryModel m;
      candidates.push_back(m);
      for (int step = 0; step < 4096; ++step) {
        const uint32_t before = m.p0();
        m.Update(bit);
        if (m.p0() == before) break;
        candidates.push_back(m);
      }
    }
    for (uint32_t t = 0; t < 4096; ++t) {
      const uint32_t target = 8 * t + 4;
      size_t best = 0;
      for (size_t c = 1; c < candidates.size(); ++c) {
        const uint32_t p = candidates[c].p0(), q = candidates[best].p0();
        const uint32_t dp = p > target ? p - target : target - p;
        const uint32_t dq = q > target ? q - target : target - q;
        if (dp < dq || (dp == dq && p < q)) best = c;
      }
      probe[t] = candidates[best];
      p0[t] = static_cast<uint16_t>(probe[t].p0());
    }
  }
};

const ProbeTable& Probes() {
  static const ProbeTable table;
  return table;
}

}  // namespace

const BinaryModel& ProbeFor(uint32_t p16) { return Probes().probe[p16 >> 4]; }
const uint16_t* ProbeP0Table() { return Probes().p0.data(); }

void LinkChildren(const OctreeLevel& level, OctreeLevel* next) {
  // spec §8.3.1: the face neighbour of a child is a sibling or a child of the
  // parent's face neighbour on that side.
  next->neighbours.resize(next->cells.size());
  auto child = [&](uint32_t p, int j) -> uint32_t {  // index of child j of p, or kNoNode
    const uint32_t occ = level.occupancy[p];
    if (!((occ >> j) & 1)) return kNoNode;
    return level.first_child[p] + kBitsSet[occ & ((1u << j) - 1)];
  };
  for (uint32_t p = 0; p < level.cells.size(); ++p) {
    const uint32_t occ = level.occupancy[p];
    for (int j = 0; j < 8; ++j) {
      if (!((occ >> j) & 1)) continue;
      std::array<uint32_t, 6>& out = next->neighbours[child(p, j)];
      for (size_t a = 0; a < 3; ++a) {
        const int bit = 1 << (2 - a);  // child index bit of axis a
        const int other = j ^ bit;     // the octant across the mid-plane of axis a
        if (j & bit) {  // upper half: -1 is a sibling, +1 is in the upper neighbour
          out[2 * a] = child(p, other);
          const uint32_t up = level.neighbours[p][2 * a + 1];
          out[2 * a + 1] = up == kNoNode ? kNoNode : child(up, other);
        } else {
          const uint32_t down = level.neighbours[p][2 * a];
          out[2 * a] = down == kNoNode ? kNoNode : child(down, other);
          out[2 * a + 1] = child(p, other);
        }
      }
    }
  }
}

}  // namespace csrbf::geom
