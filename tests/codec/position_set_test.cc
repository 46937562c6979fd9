// The set scheme (spec §8.3) from the inside: counting models and probes,
// neighbour links against brute force, direct coding of isolated points,
// clusters in one cell, and work bounded by the stream size.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "codec/geom/octree_model.h"
#include "csrbf/position_coder.h"
#include "tests/codec/shapes.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

using geom::CountingBitModel;
using geom::kNoNode;
using geom::OctreeLevel;

TEST(CountingBitModelTest, RateFollowsCountAndStaysInRange) {
  CountingBitModel m;
  EXPECT_EQ(m.p16(), 32768u);
  m.Update(0);  // n = 0: half way to 2^16
  EXPECT_EQ(m.p16(), 49152u);
  m.Update(1);  // n = 1: a third of the way to 0
  EXPECT_EQ(m.p16(), 49152u - 49152u * 21845u / 65536u);
  for (int bit = 0; bit < 2; ++bit) {
    CountingBitModel r;
    for (int i = 0; i < 5000; ++i) {
      r.Update(bit);
      ASSERT_GE(r.p16(), 1u);
      ASSERT_LE(r.p16(), 65535u);
    }
    // A long run is learnt: the coded probability of the run's bit is high.
    const uint32_t p0 = geom::ProbeFor(r.p16()).p0();
    if (bit == 0) {
      EXPECT_GT(p0, 32000u);
    } else {
      EXPECT_LT(p0, 800u);
    }
  }
}

TEST(CountingBitModelTest, ProbesAreMonotoneAndNear) {
  uint32_t last = 0;
  for (uint32_t p16 = 0; p16 < 65536; p16 += 16) {
    const uint32_t p0 = geom::ProbeFor(p16).p0();
    ASSERT_GE(p0, last) << p16;
    last = p0;
    ASSERT_GE(p0, 71u);
    ASSERT_LE(p0, 32697u);
    // Inside the §6.4 range, a probe is within 3% (of 2^15) of the wanted p0.
    const int64_t want = p16 >> 1;
    if (want > 600 && want < 32100) {
      ASSERT_LE(std::abs(int64_t(p0) - want), 1000) << p16;
    }
  }
}

// Morton-sorted distinct nodes at level d and their parents' level, with the
// parents' neighbours from brute force.
uint32_t FindIn(const std::map<std::tuple<uint32_t, uint32_t, uint32_t>, uint32_t>& m, int64_t x,
                int64_t y, int64_t z, int64_t size) {
  if (x < 0 || y < 0 || z < 0 || x >= size || y >= size || z >= size) return kNoNode;
  auto it = m.find({uint32_t(x), uint32_t(y), uint32_t(z)});
  return it == m.end() ? kNoNode : it->second;
}

void BruteNeighbours(OctreeLevel* level, int d) {
  std::map<std::tuple<uint32_t, uint32_t, uint32_t>, uint32_t> index;
  for (uint32_t i = 0; i < level->cells.size(); ++i) {
    const Cell& c = level->cells[i];
    index[{c.x, c.y, c.z}] = i;
  }
  level->neighbours.resize(level->cells.size());
  for (uint32_t i = 0; i < level->cells.size(); ++i) {
    const Cell& c = level->cells[i];
    const int64_t s = int64_t{1} << d;
    auto& n = level->neighbours[i];
    n[0] = FindIn(index, int64_t(c.x) - 1, c.y, c.z, s);
    n[1] = FindIn(index, int64_t(c.x) + 1, c.y, c.z, s);
    n[2] = FindIn(index, c.x, int64_t(c.y) - 1, c.z, s);
    n[3] = FindIn(index, c.x, int64_t(c.y) + 1, c.z, s);
    n[4] = FindIn(index, c.x, c.y, int64_t(c.z) - 1, s);
    n[5] = FindIn(index, c.x, c.y, int64_t(c.z) + 1, s);
  }
}

TEST(OctreeLinksTest, ChildNeighboursMatchBruteForce) {
  std::mt19937_64 rng(testing::TestSeed());
  for (int trial = 0; trial < 40; ++trial) {
    const int d = 1 + trial % 6;  // child level
    const uint32_t m = (1u << d) - 1;
    std::set<std::tuple<uint32_t, uint32_t, uint32_t>> used;
    std::vector<Cell> kids;
    const uint64_t room = uint64_t{m / 2 + 1} * (m / 2 + 1) * (m + 1);
    const size_t n = 1 + rng() % std::min<uint64_t>(400, room);
    // Clustered, so that many faces touch.
    while (kids.size() < n) {
      Cell c{uint32_t(rng() % (m / 2 + 1)), uint32_t(rng() % (m / 2 + 1)), uint32_t(rng()) & m};
      if (used.insert({c.x, c.y, c.z}).second) kids.push_back(c);
    }
    std::sort(kids.begin(), kids.end(), MortonLess);
    OctreeLevel parent, child;
    for (const Cell& k : kids) {
      const Cell p{k.x >> 1, k.y >> 1, k.z >> 1};
      if (parent.cells.empty() || !(parent.cells.back() == p)) {
        parent.cells.push_back(p);
        parent.occupancy.push_back(0);
        parent.first_child.push_back(static_cast<uint32_t>(child.cells.size()));
      }
      parent.occupancy.back() |= uint8_t(1u << ((k.x & 1) << 2 | (k.y & 1) << 1 | (k.z & 1)));
      child.cells.push_back(k);
    }
    BruteNeighbours(&parent, d - 1);
    geom::LinkChildren(parent, &child);
    OctreeLevel want = child;
    BruteNeighbours(&want, d);
    ASSERT_EQ(child.neighbours, want.neighbours) << "trial " << trial;
  }
}

Bytes EncodeSet(int bits, const std::vector<Cell>& cells) {
  std::vector<uint32_t> order;
  Result<Bytes> coded = EncodePositions(PositionScheme::kSet, bits, cells, &order);
  EXPECT_TRUE(coded.ok()) << coded.status().ToString();
  Result<std::vector<Cell>> got = DecodePositions(PositionScheme::kSet, bits,
                                                  static_cast<uint32_t>(cells.size()), *coded, 0);
  EXPECT_TRUE(got.ok()) << got.status().ToString();
  if (got.ok()) {
    EXPECT_EQ(got->size(), cells.size());
    for (size_t k = 0; k < got->size() && k < order.size(); ++k) {
      EXPECT_EQ((*got)[k], cells[order[k]]);
    }
  }
  return coded.ok() ? *coded : Bytes{};
}

TEST(PositionSetTest, IsolatedPointsCostTheirRawBits) {
  // Four corners of a 2^20 grid, in octants 0, 3, 5, 6 (no two share a face):
  // after the root's occupancy each is an isolated single point, coded as
  // 3 * 19 raw bits plus a flag (spec §8.3.2).
  const uint32_t m = (1u << 20) - 1;
  std::vector<Cell> corners;
  for (int j : {0, 3, 5, 6}) {
    corners.push_back({(j & 4) ? m : 0, (j & 2) ? m : 3, (j & 1) ? m - 5 : 0});
  }
  const Bytes coded = EncodeSet(20, corners);
  EXPECT_LE(coded.size() * 8, 4u * (3 * 19 + 2) + 16);
  EXPECT_GE(coded.size() * 8, 4u * 3 * 19);  // raw bits cannot be compressed
  // One point only: a chain is not needed, it is coded at level 0 directly.
  EXPECT_LE(EncodeSet(24, {{12345, 6789, 1u << 23}}).size(), 11u);
}

TEST(PositionSetTest, AllPointsInOneSmallCell) {
  // A full 16^3 block deep inside a 2^24 grid: the single-child chain above it
  // and the full occupancies below are learnt, under a bit per point, so the
  // payload is just the minimum size of spec §3.4.
  std::vector<Cell> block;
  const uint32_t base = (1u << 23) + (1u << 19) + 48;
  for (uint32_t x = 0; x < 16; ++x)
    for (uint32_t y = 0; y < 16; ++y)
      for (uint32_t z = 0; z < 16; ++z) block.push_back({base + z, base + x, base - 16 + y});
  const Bytes coded = EncodeSet(24, block);
  EXPECT_EQ(coded.size(), (block.size() + 7) / 8);
  // Two points in adjacent cells: not isolated from each other, still exact.
  EncodeSet(24, {{base, base, base}, {base + 1, base, base}});
  EncodeSet(1, {{0, 0, 0}, {1, 1, 1}});
}

TEST(PositionSetTest, EveryBitDepthWithClustersAndOutliers) {
  std::mt19937_64 rng(testing::TestSeed() + 1);
  for (int bits = 1; bits <= 24; ++bits) {
    SCOPED_TRACE(bits);
    const uint32_t m = (1u << bits) - 1;
    std::set<std::tuple<uint32_t, uint32_t, uint32_t>> used;
    std::vector<Cell> cells;
    const uint64_t grid = uint64_t{1} << std::min(3 * bits, 40);
    const size_t n = std::min<uint64_t>(grid, 200);
    const Cell centre{uint32_t(rng()) & m, uint32_t(rng()) & m, uint32_t(rng()) & m};
    while (cells.size() < n) {
      Cell c;
      if (rng() % 4 == 0) {  // outlier anywhere
        c = {uint32_t(rng()) & m, uint32_t(rng()) & m, uint32_t(rng()) & m};
      } else {  // cluster within +-3 cells of the centre
        auto near = [&](uint32_t v) {
          const int64_t w = int64_t(v) + int64_t(rng() % 7) - 3;
          return uint32_t(std::clamp<int64_t>(w, 0, m));
        };
        c = {near(centre.x), near(centre.y), near(centre.z)};
      }
      if (used.insert({c.x, c.y, c.z}).second) cells.push_back(c);
      if (used.size() >= grid) break;
    }
    EncodeSet(bits, cells);
  }
}

TEST(PositionSetTest, HugeCountIsBoundedByTheStream) {
  // spec §3.4 / §8.3.5: N <= 8 * payload bytes, and decoding work is O(N V).
  EXPECT_EQ(DecodePositions(PositionScheme::kSet, 24, 1u << 24, Bytes(64, 0), 0).status().code(),
            ErrorCode::kCorrupt);
  std::mt19937_64 rng(testing::TestSeed());
  for (int i = 0; i < 6; ++i) {
    Bytes g(1u << 13);
    for (auto& b : g) b = uint8_t(rng());
    if (i == 0) std::fill(g.begin(), g.end(), 0);
    if (i == 1) std::fill(g.begin(), g.end(), 0xFF);
    const auto t0 = std::chrono::steady_clock::now();
    Result<std::vector<Cell>> r =
        DecodePositions(PositionScheme::kSet, 24, uint32_t(g.size() * 8), g, 0);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 5.0);
    if (r.ok()) {
      EXPECT_EQ(r->size(), g.size() * 8);
    } else {
      EXPECT_TRUE(r.status().code() == ErrorCode::kCorrupt ||
                  r.status().code() == ErrorCode::kTruncated);
    }
  }
}

TEST(PositionSetTest, SphereRateDoesNotRegress) {
  // A Fibonacci sphere of 10k points at V = 12 (measured 20.65 bits per point
  // when the contexts of spec §8.3.3 were chosen).
  const testing::Oriented o = testing::Sphere(10000, 7);
  const QuantizationGrid g{{-1.1, -1.1, -1.1}, {2.2, 2.2, 2.2}, 12};
  const std::vector<Cell> cells = QuantizeAndMerge(o.points, g).cells;
  const Bytes coded = EncodeSet(12, cells);
  const double bpp = coded.size() * 8.0 / cells.size();
  std::printf("sphere 10k, V = 12: %.3f bits per point\n", bpp);
  EXPECT_LT(bpp, 20.85);
}

}  // namespace
}  // namespace csrbf
