// Quantizer (spec §5.2) and POSN schemes (spec §8): bounds, order freedom,
// round trips, hostile input.
#include "csrbf/position_coder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "tests/codec/shapes.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

QuantizationGrid UnitGrid(int bits) { return {{-1.1, -1.1, -1.1}, {2.2, 2.2, 2.2}, bits}; }

std::vector<Cell> Quantized(const std::vector<Vec3>& pts, const QuantizationGrid& g) {
  return QuantizeAndMerge(pts, g).cells;
}

auto Key(const Cell& c) { return std::make_tuple(c.x, c.y, c.z); }

TEST(QuantizerTest, WithinHalfACellAndDecodesToCentre) {
  std::mt19937_64 rng(testing::TestSeed());
  std::uniform_real_distribution<double> u(-1.1, 1.1);
  for (int bits : {1, 2, 7, 12, 20, 24}) {
    const QuantizationGrid g = UnitGrid(bits);
    const double step = std::ldexp(2.2, -bits);
    for (int i = 0; i < 2000; ++i) {
      const Vec3 p{u(rng), u(rng), u(rng)};
      const Cell c = QuantizePosition(p, g);
      ASSERT_LT(c.x, 1u << bits);
      const Vec3 q = DequantizePosition(c, g);
      for (int a = 0; a < 3; ++a) {
        ASSERT_LE(std::fabs(q[a] - p[a]), step * 0.5 * (1 + 1e-9)) << bits;
      }
      // Requantizing the centre gives the same cell.
      ASSERT_EQ(QuantizePosition(q, g), c);
    }
  }
}

TEST(QuantizerTest, ExactFormulaAndDegenerateAxes) {
  const QuantizationGrid g{{1.0, 2.0, 3.0}, {8.0, 0.0, 1.0}, 3};
  const Vec3 p = DequantizePosition({5, 0, 7}, g);
  EXPECT_EQ(p.x, 1.0 + 5.5);
  EXPECT_EQ(p.y, 2.0);
  EXPECT_EQ(p.z, 3.0 + 7.5 / 8);
  EXPECT_EQ(QuantizePosition({100, 5, -7}, g), (Cell{7, 0, 0}));
  EXPECT_EQ(QuantizePosition({NAN, 2, 3}, g), (Cell{0, 0, 0}));
}

TEST(QuantizerTest, MergeReportsMembers) {
  const QuantizationGrid g{{0, 0, 0}, {1, 1, 1}, 2};
  const std::vector<Vec3> pts = {{0.1, 0.1, 0.1}, {0.9, 0.9, 0.9}, {0.2, 0.2, 0.2}, {0.15, 0.1, 0.1}};
  const MergedCells m = QuantizeAndMerge(pts, g);
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_EQ(m.merged_points, 2u);
  EXPECT_EQ(m.members[0], (std::vector<uint32_t>{0, 2, 3}));
  EXPECT_EQ(m.members[1], (std::vector<uint32_t>{1}));
}

TEST(MortonTest, MatchesBitInterleaving) {
  std::mt19937_64 rng(testing::TestSeed());
  auto code = [](const Cell& c) {
    unsigned __int128 m = 0;
    for (int b = 23; b >= 0; --b) {
      m = m << 3 | ((c.x >> b) & 1) << 2 | ((c.y >> b) & 1) << 1 | ((c.z >> b) & 1);
    }
    return m;
  };
  for (int i = 0; i < 20000; ++i) {
    const int bits = 1 + rng() % 24;
    const uint32_t m = (1u << bits) - 1;
    Cell a{uint32_t(rng()) & m, uint32_t(rng()) & m, uint32_t(rng()) & m};
    Cell b{uint32_t(rng()) & m, uint32_t(rng()) & m, uint32_t(rng()) & m};
    if (i % 3 == 0) b.y = a.y;
    ASSERT_EQ(MortonLess(a, b), code(a) < code(b));
  }
}

class PositionSchemeTest : public ::testing::TestWithParam<PositionScheme> {};

void ExpectRoundTrip(PositionScheme s, int bits, const std::vector<Cell>& cells,
                     size_t* bytes = nullptr) {
  std::vector<uint32_t> order;
  Result<Bytes> coded = EncodePositions(s, bits, cells, &order);
  ASSERT_TRUE(coded.ok()) << coded.status().ToString();
  ASSERT_GE(coded->size(), (cells.size() + 7) / 8);
  Result<std::vector<Cell>> got =
      DecodePositions(s, bits, static_cast<uint32_t>(cells.size()), *coded, 1000);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  ASSERT_EQ(got->size(), cells.size());
  ASSERT_EQ(order.size(), cells.size());
  std::vector<bool> seen(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) {
    ASSERT_LT(order[k], cells.size());
    ASSERT_FALSE(seen[order[k]]);
    seen[order[k]] = true;
    ASSERT_EQ((*got)[k], cells[order[k]]) << k;
    if (s == PositionScheme::kPaper) {
      ASSERT_EQ(order[k], k);
    }
    if (s == PositionScheme::kSet && k > 0) {
      ASSERT_TRUE(MortonLess((*got)[k - 1], (*got)[k]));
    }
  }
  if (bytes) *bytes = coded->size();
}

TEST_P(PositionSchemeTest, RandomCellsEveryBitDepth) {
  std::mt19937_64 rng(testing::TestSeed());
  for (int bits = 1; bits <= 24; ++bits) {
    const uint64_t cells_in_grid = uint64_t{1} << std::min(3 * bits, 40);
    const size_t n = std::min<uint64_t>(cells_in_grid, 1 + rng() % 300);
    std::set<std::tuple<uint32_t, uint32_t, uint32_t>> used;
    std::vector<Cell> cells;
    const uint32_t m = (1u << bits) - 1;
    while (cells.size() < n) {
      Cell c{uint32_t(rng()) & m, uint32_t(rng()) & m, uint32_t(rng()) & m};
      if (used.insert(Key(c)).second) cells.push_back(c);
    }
    SCOPED_TRACE(bits);
    ExpectRoundTrip(GetParam(), bits, cells);
  }
}

TEST_P(PositionSchemeTest, FullGridOnePointAndExtremes) {
  std::vector<Cell> full;
  for (uint32_t x = 0; x < 4; ++x)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t z = 0; z < 4; ++z) full.push_back({z, x, y});
  ExpectRoundTrip(GetParam(), 2, full);
  ExpectRoundTrip(GetParam(), 1, {{1, 0, 1}});
  const uint32_t m = (1u << 24) - 1;
  ExpectRoundTrip(GetParam(), 24, {{m, m, m}});
  ExpectRoundTrip(GetParam(), 24, {{m, m, m}, {0, 0, 0}, {m, 0, m}, {m - 1, m, m}});
}

TEST_P(PositionSchemeTest, SurfacesAndReportSize) {
  for (int n : {1000, 4000}) {
    const testing::Oriented o = testing::Sphere(n, testing::TestSeed());
    const std::vector<Cell> cells = Quantized(o.points, UnitGrid(12));
    size_t bytes = 0;
    ExpectRoundTrip(GetParam(), 12, cells, &bytes);
    std::printf("sphere n=%zu scheme=%d: %.2f bits/point\n", cells.size(), int(GetParam()),
                bytes * 8.0 / cells.size());
  }
}

TEST_P(PositionSchemeTest, RejectsBadArguments) {
  std::vector<uint32_t> order;
  EXPECT_EQ(EncodePositions(GetParam(), 12, std::vector<Cell>{{1, 2, 3}, {1, 2, 3}}, &order)
                .status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodePositions(GetParam(), 2, std::vector<Cell>{{4, 0, 0}}, &order).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodePositions(GetParam(), 0, std::vector<Cell>{{0, 0, 0}}, &order).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(EncodePositions(GetParam(), 12, std::vector<Cell>{}, &order).ok());
  const Bytes tiny(2, 0);
  EXPECT_EQ(DecodePositions(GetParam(), 12, 100, tiny, 0).status().code(), ErrorCode::kCorrupt);
  EXPECT_EQ(DecodePositions(GetParam(), 1, 9, Bytes(8, 0), 0).status().code(),
            ErrorCode::kCorrupt);
}

TEST_P(PositionSchemeTest, TruncationsAndBitFlipsFailCleanly) {
  const testing::Oriented o = testing::Torus(60, testing::TestSeed());
  const std::vector<Cell> cells = Quantized(o.points, {{-1.5, -1.5, -0.5}, {3, 3, 1}, 10});
  const uint32_t n = static_cast<uint32_t>(cells.size());
  Result<Bytes> coded = EncodePositions(GetParam(), 10, cells, nullptr);
  ASSERT_TRUE(coded.ok());
  for (size_t len = 0; len <= coded->size(); ++len) {
    Bytes cut(coded->begin(), coded->begin() + len);
    Result<std::vector<Cell>> r = DecodePositions(GetParam(), 10, n, cut, 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), n);
    } else {
      ASSERT_NE(r.status().code(), ErrorCode::kOk);
    }
  }
  for (size_t bit = 0; bit < coded->size() * 8; ++bit) {
    Bytes f = *coded;
    f[bit / 8] ^= uint8_t(1u << (bit % 8));
    Result<std::vector<Cell>> r = DecodePositions(GetParam(), 10, n, f, 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), n);
      for (const Cell& c : *r) ASSERT_LT(std::max({c.x, c.y, c.z}), 1u << 10);
    } else {
      const ErrorCode code = r.status().code();
      ASSERT_TRUE(code == ErrorCode::kCorrupt || code == ErrorCode::kTruncated);
    }
  }
  // Random garbage of many sizes and wrong counts.
  std::mt19937_64 rng(testing::TestSeed());
  for (int i = 0; i < 300; ++i) {
    Bytes g(1 + rng() % 64);
    for (auto& b : g) b = uint8_t(rng());
    const uint32_t count = 1 + rng() % (8 * g.size());
    Result<std::vector<Cell>> r = DecodePositions(GetParam(), 1 + rng() % 24, count, g, 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), count);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, PositionSchemeTest,
                         ::testing::Values(PositionScheme::kPaper, PositionScheme::kSet));

}  // namespace
}  // namespace csrbf
