// spec §8.3: the set scheme, encoding half (codec/geom/position_set.cc
// describes the octree).
#include <algorithm>

#include "codec/geom/encode/position_schemes_encode.h"
#include "codec/geom/octree_model.h"

namespace csrbf::geom {
namespace {

// The mirror of DecodeCountingBit (octree_model.h, spec §8.3.4).
void EncodeCountingBit(RangeEncoder& enc, CountingBitModel& m, int bit, const uint16_t* probes) {
  enc.EncodeBitP0(probes[m.p16() >> 4], bit);
  m.Update(bit);
}

}  // namespace

void EncodeSetPositions(int bits, std::span<const Cell> sorted, RangeEncoder& enc) {
  struct Range {
    uint32_t begin, end;
  };
  OctreeContexts ctx;
  OctreeLevel level = RootLevel(), next;
  std::vector<Range> ranges = {{0, static_cast<uint32_t>(sorted.size())}}, next_ranges;
  std::vector<Range> child_ranges;  // 8 per node of the level
  for (int d = 0; d < bits; ++d) {
    const int remaining = bits - d;  // spec §8.3.1: bits per axis below a level-d node
    const int shift = remaining - 1;
    const size_t size = level.cells.size();
    // Occupancy bytes first (a context reads the lower neighbours'); a directly
    // coded node keeps 0.
    level.occupancy.assign(size, 0);
    level.first_child.assign(size, 0);
    child_ranges.resize(size * 8);
    std::vector<uint8_t> direct(size, 0);
    for (size_t n = 0; n < size; ++n) {
      uint32_t i = ranges[n].begin;
      uint32_t occ = 0;
      for (int j = 0; j < 8; ++j) {  // children in Morton order are contiguous
        const uint32_t b = i;
        while (i < ranges[n].end && ChildIndex(sorted[i], shift) == j) ++i;
        child_ranges[n * 8 + j] = {b, i};
        if (i > b) occ |= 1u << j;
      }
      const auto& nb = level.neighbours[n];
      const bool isolated = std::all_of(nb.begin(), nb.end(), [](uint32_t v) { return v == kNoNode; });
      direct[n] = isolated && remaining >= 2 && ranges[n].end - ranges[n].begin == 1;
      if (!direct[n]) level.occupancy[n] = static_cast<uint8_t>(occ);
    }
    next.cells.clear();
    next_ranges.clear();
    for (size_t n = 0; n < size; ++n) {
      const Neighbourhood nb = GetNeighbourhood(level, n);
      if (nb.mask == 0 && remaining >= 2) {  // spec §8.3.2 step 2: direct coding
        EncodeCountingBit(enc, ctx.Direct(remaining), direct[n], ctx.probes());
        if (direct[n]) {
          const Cell& c = sorted[ranges[n].begin];
          const uint32_t low = (1u << remaining) - 1;
          enc.EncodeBits(c.x & low, remaining);
          enc.EncodeBits(c.y & low, remaining);
          enc.EncodeBits(c.z & low, remaining);
          continue;
        }
      }
      // spec §8.3.2 step 3: occupancy.
      const uint32_t occ = level.occupancy[n];
      level.first_child[n] = static_cast<uint32_t>(next.cells.size());
      int so_far = 0;
      for (int j = 0; j < 8; ++j) {
        const int occupied = (occ >> j) & 1;
        if (!(j == 7 && so_far == 0)) {
          EncodeCountingBit(enc, ctx.Occupancy(nb, occ, j, so_far), occupied, ctx.probes());
        }
        if (occupied) {
          ++so_far;
          next.cells.push_back(ChildCell(level.cells[n], j));
          next_ranges.push_back(child_ranges[n * 8 + j]);
        }
      }
    }
    LinkChildren(level, &next);
    std::swap(level, next);
    ranges.swap(next_ranges);
  }
}

}  // namespace csrbf::geom
