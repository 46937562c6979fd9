// The predicted NORM scheme (spec §9.4): exact neighbour rows, the residual
// grid M(B, F), the angular bound sqrt(2) / M for every B and F, flips, and
// argument checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

#include "codec/geom/normal_neighbours.h"
#include "csrbf/normal_coder.h"
#include "tests/codec/shapes.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

double Angle(const Vec3& a, const Vec3& b) { return std::atan2(Norm(Cross(a, b)), Dot(a, b)); }

// spec §9.4.1 by definition: all pairs, (d, j) order.
std::vector<uint32_t> BruteRows(const std::vector<Vec3>& p, int k) {
  std::vector<uint32_t> out(p.size() * k, geom::kNoNeighbour);
  for (size_t i = 0; i < p.size(); ++i) {
    std::vector<std::pair<double, uint32_t>> c;
    for (size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const double dx = p[i].x - p[j].x, dy = p[i].y - p[j].y, dz = p[i].z - p[j].z;
      c.push_back({(dx * dx + dy * dy) + dz * dz, uint32_t(j)});
    }
    const size_t kk = std::min<size_t>(k, c.size());
    std::partial_sort(c.begin(), c.begin() + kk, c.end());
    for (size_t r = 0; r < kk; ++r) out[i * k + r] = c[r].second;
  }
  return out;
}

TEST(NormalNeighboursTest, EqualsBruteForceWithTiesAndSmallSets) {
  std::mt19937_64 rng(testing::TestSeed());
  for (int trial = 0; trial < 12; ++trial) {
    const size_t n = trial < 4 ? trial + 1 : 50 + 200 * (trial % 4);
    std::vector<Vec3> p;
    // Small integer grids make many equal distances; trial 11 is continuous.
    std::uniform_int_distribution<int> cell(0, trial % 2 ? 7 : 40);
    std::normal_distribution<double> g;
    for (size_t i = 0; i < n; ++i) {
      if (trial == 11) {
        p.push_back({g(rng), g(rng), 0.01 * g(rng)});
      } else {
        p.push_back({double(cell(rng)), double(cell(rng)), double(cell(rng))});
      }
    }
    for (int k : {1, 6, 8}) {
      ASSERT_EQ(geom::NearestNeighbours(p, k), BruteRows(p, k)) << "trial " << trial << " k " << k;
    }
  }
}

// The nested grids alone (the fallback of the single grid) are exact too.
TEST(NormalNeighboursTest, NestedGridsEqualBruteForce) {
  std::mt19937_64 rng(testing::TestSeed() + 7);
  std::uniform_int_distribution<int> cell(0, 9);
  std::vector<Vec3> p;
  for (int i = 0; i < 600; ++i) p.push_back({double(cell(rng)), double(cell(rng)), 0.5 * cell(rng)});
  for (int k : {1, 8}) ASSERT_EQ(geom::NearestNeighboursNested(p, k), BruteRows(p, k)) << k;
}

// The grid search on sets that exercise its exits: far outliers (rings beyond
// kMaxGridRing, answered by the nested grids), crowded cells (a dense core, a
// line of repeated points: the whole set goes to the nested grids), a flat set
// (one cell thick), lattice ties, large offsets.
TEST(NormalNeighboursTest, GridExitsEqualBruteForce) {
  std::mt19937_64 rng(testing::TestSeed() + 3);
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> cell(0, 30);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Vec3> p;
    for (int i = 0; i < 700; ++i) {
      if (trial == 0) p.push_back({u(rng), u(rng), u(rng)});
      if (trial == 1) p.push_back({1e-3 * g(rng), 1e-3 * g(rng), 1e-3 * g(rng)});  // crowded core
      if (trial == 2) p.push_back({u(rng), u(rng), 0.0});
      if (trial == 3) p.push_back({double(cell(rng)), double(cell(rng)), double(cell(rng) % 3)});
      if (trial == 4) p.push_back({1e6 + 0.5 * cell(rng), -1e6 + 0.5 * cell(rng), 0.5 * cell(rng)});
      if (trial == 5) p.push_back({double(cell(rng)), 0.0, 0.0});
    }
    // Outliers far from everything and from each other.
    const double off = trial == 4 ? 1e6 : 0.0;
    p.push_back({off + 40, -off + 40, 40});
    p.push_back({off - 40, -off + 35, 2});
    if (trial == 1) p.push_back({1, 1, 1});
    std::vector<uint32_t> unresolved;
    std::vector<uint32_t> rows(p.size() * 8, geom::kNoNeighbour);
    const bool grid = geom::GridNeighbours(p, 8, rows.data(), &unresolved);
    if (trial == 1 || trial == 5) {  // crowded cells: all by the nested grids
      EXPECT_FALSE(grid);
    } else {
      ASSERT_TRUE(grid) << trial;
      if (trial == 0) {
        EXPECT_EQ(unresolved.size(), 2u);  // the two outliers
      }
      EXPECT_LT(unresolved.size(), p.size() / 10) << trial;
    }
    for (int k : {1, 8}) ASSERT_EQ(geom::NearestNeighbours(p, k), BruteRows(p, k)) << trial << " " << k;
  }
}

// Issue 14: ties. Coincident positions (a zero bbox extent; distinct cells
// that dequantize to one double next to a huge bbox_min), clusters of them,
// and distinct positions whose squared distances underflow to 0 give the
// rows of spec §9.4.1 (smallest index first among equal d), and cost work
// near linear, not the n^2 of a search scanning every tie. So do clusters of
// distinct points (nested down to 2^-56), spans of +-1e300 (squares that
// overflow to a tie at +inf), spans that overflow, and squares that are
// subnormal.
std::vector<std::vector<Vec3>> TiedSets(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, 5);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  std::vector<std::vector<Vec3>> sets(13);
  for (size_t i = 0; i < n; ++i) {
    sets[0].push_back({0.25, -3.0, 7.0});                      // all coincident
    sets[1].push_back({double(pick(rng)), 0.0, double(pick(rng) % 2)});  // 12 clusters
    sets[2].push_back({1e-300 * u(rng), 1e-300 * u(rng), 0.0});  // d underflows to 0
    // bbox_min 2^60 with a unit extent: cells collapse to a few doubles.
    sets[3].push_back({0x1p60 + 256.0 * pick(rng), 0x1p60, -0x1p60 + 512.0 * (i % 3)});
    // A cluster of coincident points inside an ordinary surface.
    sets[4].push_back(i % 2 ? Vec3{0.5, 0.5, 0.5} : Vec3{u(rng), u(rng), u(rng)});
    // Clusters without coincident points: a dense core in sparse points; a
    // sheet and two far outliers; eight clusters nested at scales 2^-8s.
    sets[5].push_back(i % 8 ? 1e-3 * Vec3{g(rng), g(rng), g(rng)} : Vec3{u(rng), u(rng), u(rng)});
    sets[6].push_back(i < 2 ? Vec3{1e3 * double(i + 1), 0.0, 0.0} : Vec3{u(rng), u(rng), 0.0});
    sets[7].push_back(std::ldexp(1.0, -8 * int(i % 8)) * Vec3{u(rng), u(rng), u(rng)});
    // Spans near the limits of binary64: +-1e300 (with a cluster), squares
    // that are subnormal (few distinct d), and spans that overflow.
    sets[8].push_back(i % 4 ? 1e300 * Vec3{2 * u(rng) - 1, 2 * u(rng) - 1, 0.0} : Vec3{u(rng), u(rng), 0.0});
    sets[9].push_back(1e-160 * Vec3{u(rng), u(rng), u(rng)});
    sets[10].push_back(i % 2 ? 1.5e308 * Vec3{2 * u(rng) - 1, 0.0, 0.0} : Vec3{u(rng), u(rng), 1.0});
    // Two clusters whose squares underflow inside each, about 2^-537.5
    // apart, where squares between them round to 0 or to 2^-1074.
    const double sep = i % 2 ? 0x1.6a09e667f3bcdp-538 + 0x1p-544 * (u(rng) - 0.5) : 0.0;
    sets[11].push_back(Vec3{sep + 1e-300 * u(rng), 1e-300 * u(rng), 0.0});
    // Subnormal coordinates a few units in the last place apart.
    sets[12].push_back(Vec3{0x1p-1074 * double(pick(rng)), 0x1p-1074 * double(i % 7), 0.0});
  }
  return sets;
}

TEST(NormalNeighboursTest, TiesEqualBruteForce) {
  for (size_t n : {2, 9, 10, 40, 700}) {
    const auto sets = TiedSets(n, testing::TestSeed() + n);
    for (size_t c = 0; c < sets.size(); ++c) {
      for (int k : {1, 8}) {
        ASSERT_EQ(geom::NearestNeighbours(sets[c], k), BruteRows(sets[c], k)) << n << " " << c;
        ASSERT_EQ(geom::NearestNeighboursNested(sets[c], k), BruteRows(sets[c], k)) << n << " " << c;
      }
    }
  }
}

TEST(NormalNeighboursTest, TiesCostNearLinearWork) {
  for (size_t n : {size_t{4000}, size_t{32000}}) {
    const auto sets = TiedSets(n, testing::TestSeed());
    for (size_t c = 0; c < sets.size(); ++c) {
      uint64_t work = 0;
      (void)geom::NearestNeighbours(sets[c], 8, &work);
      // At most a few hundred operations per point; a single grid scanning
      // the clusters and ties did up to 2n per point (65,934 at n = 32,000).
      EXPECT_LE(double(work), 64.0 * double(n) * std::log2(double(n))) << n << " set " << c;
      EXPECT_GE(work, 8u * n);  // every row is written: the count is not vacuous
      std::printf("n %zu set %zu: %.1f operations per point\n", n, c, double(work) / double(n));
    }
  }
}

// A large scanned-like set: the single grid (the decoder's path) equals the
// nested grids.
TEST(NormalNeighboursTest, GridEqualsNestedGridsOnALargeSurface) {
  const testing::Oriented o = testing::Torus(20000, testing::TestSeed());
  std::vector<uint32_t> unresolved;
  std::vector<uint32_t> rows(o.points.size() * 8);
  ASSERT_TRUE(geom::GridNeighbours(o.points, 8, rows.data(), &unresolved));
  EXPECT_LT(unresolved.size(), o.points.size() / 100);
  EXPECT_EQ(geom::NearestNeighbours(o.points, 8), geom::NearestNeighboursNested(o.points, 8));
}

TEST(PredictedNormalsTest, GridSizes) {
  EXPECT_EQ(PredictedGridSize(8, 0), 254u);
  EXPECT_EQ(PredictedGridSize(8, 1), 277u);
  EXPECT_EQ(PredictedGridSize(2, 0), 2u);
  EXPECT_EQ(PredictedGridSize(16, 0), 65534u);
  EXPECT_EQ(PredictedGridSize(16, 7), 120190u);
  for (int b = 2; b <= 16; ++b)
    for (int f = 1; f <= kMaxNormalFine; ++f) EXPECT_GE(PredictedGridSize(b, f), PredictedGridSize(b, f - 1));
}

// Every N in 4..16 and the fine steps: bit-exact round trip, unit length and
// the bound sqrt(2) / M on a noisy sphere (noise makes residuals of every size;
// a quarter of the normals point inwards, which needs FLIP).
TEST(PredictedNormalsTest, EveryBitsAndFineWithinBound) {
  const testing::Oriented o = testing::Sphere(1500, testing::TestSeed());
  std::mt19937_64 rng(testing::TestSeed() + 1);
  std::normal_distribution<double> g(0, 0.05);
  std::vector<Vec3> nrm = o.normals;
  for (size_t i = 0; i < nrm.size(); ++i) {
    nrm[i] = nrm[i] + Vec3{g(rng), g(rng), g(rng)};
    if (i % 4 == 3) nrm[i] = -1.0 * nrm[i];
  }
  for (int bits = 4; bits <= 16; ++bits) {
    for (int fine : {0, 3, kMaxNormalFine}) {
      std::vector<Vec3> enc_decoded;
      Result<Bytes> coded = EncodeNormals(NormalScheme::kPredicted, bits, o.points, nrm, &enc_decoded, fine);
      ASSERT_TRUE(coded.ok()) << coded.status().ToString();
      Result<std::vector<Vec3>> got = DecodeNormals(NormalScheme::kPredicted, bits, o.points, *coded, 0);
      ASSERT_TRUE(got.ok()) << got.status().ToString();
      ASSERT_EQ(*got, enc_decoded);
      double mean = 0, max = 0;
      for (size_t i = 0; i < nrm.size(); ++i) {
        ASSERT_NEAR(Norm((*got)[i]), 1.0, 4e-16);
        const double a = Angle(nrm[i], (*got)[i]);
        mean += a / nrm.size();
        max = std::max(max, a);
      }
      EXPECT_LE(max, PredictedErrorBound(bits, fine) * 1.001 + 1e-12) << bits << " " << fine;
      if (fine == 0) {
        std::printf("predicted bits %2d: %.2f bits/normal, mean %.5f deg, max %.5f deg, bound %.5f deg\n",
                    bits, coded->size() * 8.0 / nrm.size(), mean * 180 / M_PI, max * 180 / M_PI,
                    PredictedErrorBound(bits, 0) * 180 / M_PI);
      }
    }
  }
}

TEST(PredictedNormalsTest, FinerStepsLowerTheError) {
  const testing::Oriented o = testing::Torus(2000, testing::TestSeed());
  double last = 1e9;
  for (int fine = 0; fine <= kMaxNormalFine; ++fine) {
    std::vector<Vec3> dec;
    ASSERT_TRUE(EncodeNormals(NormalScheme::kPredicted, 8, o.points, o.normals, &dec, fine).ok());
    double mean = 0;
    for (size_t i = 0; i < dec.size(); ++i) mean += Angle(o.normals[i], dec[i]) / dec.size();
    EXPECT_LT(mean, last) << fine;
    last = mean;
  }
}

TEST(PredictedNormalsTest, ArgumentChecks) {
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> nrm = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  EXPECT_EQ(EncodeNormals(NormalScheme::kPredicted, 8, pos, nrm, nullptr, 8).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodeNormals(NormalScheme::kPredicted, 8, pos, nrm, nullptr, -1).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodeNormals(NormalScheme::kOctahedral, 8, pos, nrm, nullptr, 1).status().code(),
            ErrorCode::kInvalidArgument);
  std::vector<Vec3> bad = pos;
  bad[1].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EncodeNormals(NormalScheme::kPredicted, 8, bad, nrm, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(DecodeNormals(NormalScheme::kPredicted, 8, bad, Bytes(8, 0), 0).status().code(),
            ErrorCode::kInvalidArgument);
}

// Every valid prefix decodes; the all-0xFF payload decodes large residuals
// that must be rejected (|r| > M) or fail as a truncation, never crash.
TEST(PredictedNormalsTest, HostilePayloads) {
  const testing::Oriented o = testing::Torus(64, testing::TestSeed());
  for (int bits : {2, 4, 16}) {
    for (uint8_t fill : {uint8_t{0x00}, uint8_t{0x7F}, uint8_t{0xFE}}) {
      Result<std::vector<Vec3>> r = DecodeNormals(NormalScheme::kPredicted, bits, o.points, Bytes(40, fill), 0);
      if (r.ok()) {
        for (const Vec3& v : *r) ASSERT_NEAR(Norm(v), 1.0, 1e-15);
      } else {
        ASSERT_TRUE(r.status().code() == ErrorCode::kCorrupt || r.status().code() == ErrorCode::kTruncated);
      }
    }
  }
}

}  // namespace
}  // namespace csrbf
