#include "format/cell_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

namespace csrbf {
namespace {

// The points within squared distance r2 of q, by brute force, ascending.
std::vector<uint32_t> BruteWithin(const std::vector<Vec3>& p, const Vec3& q, double r2) {
  std::vector<uint32_t> out;
  for (size_t j = 0; j < p.size(); ++j) {
    const Vec3 d = p[j] - q;
    if (Dot(d, d) <= r2) out.push_back(uint32_t(j));
  }
  return out;
}

// The same through the grid, scanning the cells of Coord(q - r) .. Coord(q + r).
std::vector<uint32_t> GridWithin(const CellGrid& g, const std::vector<Vec3>& p, const Vec3& q,
                                 double r) {
  std::vector<uint32_t> out;
  const int64_t x0 = g.Coord(q.x - r, 0), x1 = g.Coord(q.x + r, 0);
  for (int64_t z = g.Coord(q.z - r, 2); z <= g.Coord(q.z + r, 2); ++z) {
    for (int64_t y = g.Coord(q.y - r, 1); y <= g.Coord(q.y + r, 1); ++y) {
      uint32_t b = 0, e = 0;
      g.Row(x0, x1, y, z, &b, &e);
      for (uint32_t s = b; s < e; ++s) {
        const uint32_t j = g.order()[s];
        const Vec3 d = p[j] - q;
        if (Dot(d, d) <= r * r) out.push_back(j);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Vec3> Random(size_t n, double scale, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = {u(*rng), u(*rng), u(*rng)};
  return p;
}

// Sets with the traits a hostile file can give: random, clustered (a dense
// ball inside a huge box), tied (every point on a few positions), one cell,
// degenerate (zero extent on an axis) and huge spans.
std::vector<std::vector<Vec3>> Sets() {
  std::mt19937_64 rng(7);
  std::vector<std::vector<Vec3>> sets;
  sets.push_back(Random(500, 1.0, &rng));
  std::vector<Vec3> cluster = Random(400, 1e-6, &rng);
  for (const Vec3& v : Random(5, 1e6, &rng)) cluster.push_back(v);
  sets.push_back(cluster);
  std::vector<Vec3> tied;
  for (int i = 0; i < 300; ++i) tied.push_back({double(i % 3), 0.5 * double(i % 2), 0});
  sets.push_back(tied);
  sets.push_back(std::vector<Vec3>(200, Vec3{2, 2, 2}));
  std::vector<Vec3> flat = Random(300, 1.0, &rng);
  for (Vec3& v : flat) v.z = 0;
  sets.push_back(flat);
  sets.push_back({{-1e300, 0, 0}, {1e300, 1, 0}, {0, -1e300, 1e300}, {0, 0, 0}});
  return sets;
}

TEST(CellGridTest, RadiusQueriesEqualBruteForceDenseAndSparse) {
  std::mt19937_64 rng(3);
  int set = 0;
  for (const std::vector<Vec3>& p : Sets()) {
    for (const double cell : {0.05, 0.3, 1e-7}) {
      const CellGrid dense(p, cell, 1u << 22), sparse(p, cell, 0);
      ASSERT_FALSE(sparse.dense());
      std::vector<Vec3> queries(p.begin(), p.begin() + std::min<size_t>(p.size(), 60));
      for (const Vec3& v : Random(20, 1.5, &rng)) queries.push_back(v);
      for (const Vec3& q : queries) {
        for (const double r : {cell, 2.5 * cell}) {
          const std::vector<uint32_t> want = BruteWithin(p, q, r * r);
          if (dense.dense()) {
            ASSERT_EQ(GridWithin(dense, p, q, r), want) << set << " " << cell;
          }
          ASSERT_EQ(GridWithin(sparse, p, q, r), want) << set << " " << cell;
        }
      }
    }
    ++set;
  }
}

TEST(CellGridTest, VisitingOrderIsCellMajorThenIndex) {
  for (const std::vector<Vec3>& p : Sets()) {
    for (const uint64_t dense_cells : {uint64_t{1} << 22, uint64_t{0}}) {
      const CellGrid g(p, 0.1, dense_cells);
      ASSERT_EQ(g.size(), p.size());
      auto key = [&](uint32_t j) {
        return std::make_tuple(g.Coord(p[j].z, 2), g.Coord(p[j].y, 1), g.Coord(p[j].x, 0), j);
      };
      std::vector<uint32_t> seen(g.order().begin(), g.order().end());
      for (size_t q = 1; q < seen.size(); ++q) ASSERT_LT(key(seen[q - 1]), key(seen[q]));
      std::sort(seen.begin(), seen.end());
      for (size_t q = 0; q < seen.size(); ++q) ASSERT_EQ(seen[q], q);
      // Every row's run holds exactly the points of its cells, the same in
      // both lookups (the dense table and the sorted keys).
      const CellGrid other(p, 0.1, dense_cells ? 0 : uint64_t{1} << 22);
      for (const Vec3& v : p) {
        const int64_t x = g.Coord(v.x, 0), y = g.Coord(v.y, 1), z = g.Coord(v.z, 2);
        uint32_t b = 0, e = 0, b2 = 0, e2 = 0;
        g.Row(x - 1, x + 1, y, z, &b, &e);
        other.Row(x - 1, x + 1, y, z, &b2, &e2);
        ASSERT_LT(b, e);
        ASSERT_EQ(b, b2);
        ASSERT_EQ(e, e2);
      }
    }
  }
}

TEST(CellGridTest, OutsideRowsAreEmptyAndCoordinatesClamp) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 1, 1}};
  const CellGrid g(p, 0.25, 1000);
  EXPECT_EQ(g.dims(0), 5);
  EXPECT_EQ(g.Coord(-5, 0), 0);
  EXPECT_EQ(g.Coord(std::numeric_limits<double>::quiet_NaN(), 1), 0);
  EXPECT_EQ(g.Coord(1e300, 2), 4);
  uint32_t b = 7, e = 7;
  g.Row(0, 4, 5, 0, &b, &e);
  EXPECT_EQ(b, e);
  g.Row(3, 1, 0, 0, &b, &e);
  EXPECT_EQ(b, e);
  g.Row(-10, 10, 0, 0, &b, &e);
  EXPECT_EQ(e - b, 1u);
}

// Rings 0, 1, ... around any cell visit every cell and point exactly once,
// and RingGap bounds the distance to every point not yet visited.
TEST(CellGridTest, RingsVisitEachCellOnceAndTheGapBoundsTheRest) {
  for (const std::vector<Vec3>& p : Sets()) {
    for (const uint64_t dense_cells : {uint64_t{1} << 22, uint64_t{0}}) {
      const CellGrid g(p, 0.2, dense_cells);
      const double cells = double(g.dims(0)) * double(g.dims(1)) * double(g.dims(2));
      if (cells > 1e5) continue;  // a huge-span set: too many rings to walk here
      for (size_t i = 0; i < p.size(); i += 17) {
        const Vec3 q = p[i] + Vec3{0.05, -0.03, 0.01};
        const int64_t c[3] = {g.Coord(q.x, 0), g.Coord(q.y, 1), g.Coord(q.z, 2)};
        std::vector<int> seen(p.size(), 0);
        uint64_t visited_cells = 0;
        const int64_t rings = std::max({g.dims(0), g.dims(1), g.dims(2)});
        for (int64_t r = 0; r <= rings; ++r) {
          g.ForEachRingRow(c, r, [&](uint32_t b, uint32_t e, uint64_t n) {
            visited_cells += n;
            for (uint32_t s = b; s < e; ++s) ++seen[g.order()[s]];
          });
          const double gap = g.RingGap(q, c, r);
          for (size_t j = 0; j < p.size(); ++j) {
            if (seen[j]) continue;
            const Vec3 d = p[j] - q;
            ASSERT_GE(std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)}), gap - 1e-9);
          }
        }
        EXPECT_EQ(visited_cells, uint64_t(cells));
        for (size_t j = 0; j < p.size(); ++j) ASSERT_EQ(seen[j], 1) << j;
      }
    }
  }
}

TEST(CellGridTest, SupportCellBoundsTheTableForEverySpan) {
  const Vec3 lo{0, 0, 0};
  for (const double span : {1.0, 1e3, 1e300}) {
    for (const double reach : {1e-300, 1e-3, 0.5}) {
      const Vec3 hi{span, span, span};
      const double cell = CellGrid::SupportCell(reach, lo, hi, 10);
      EXPECT_GE(cell, reach);
      double total = 1;
      for (int a = 0; a < 3; ++a) total *= std::floor(span / cell) + 1.0;
      EXPECT_LE(total, 4096.0) << span << " " << reach;
      const std::vector<Vec3> p = {lo, hi};
      EXPECT_TRUE(CellGrid(p, cell, 4096).dense());
    }
  }
  // Cells of the reach itself when they fit.
  EXPECT_EQ(CellGrid::SupportCell(0.5, lo, Vec3{1, 1, 1}, 10), 0.5);
}

}  // namespace
}  // namespace csrbf
