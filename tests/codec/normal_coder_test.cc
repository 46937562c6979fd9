// Octahedral map (spec §9.1) and NORM schemes (spec §9): unit length, angular
// bounds, bit-exact encoder/decoder agreement, hostile input.
#include "csrbf/normal_coder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "csrbf/position_coder.h"
#include "tests/codec/shapes.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

double Angle(const Vec3& a, const Vec3& b) {
  return std::atan2(Norm(Cross(a, b)), Dot(a, b));
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v{g(rng), g(rng), g(rng)};
  return (1 / Norm(v)) * v;
}

TEST(OctahedralTest, UnitLengthAndWithinBoundEveryBits) {
  std::mt19937_64 rng(testing::TestSeed());
  for (int bits = 2; bits <= 16; ++bits) {
    double sum = 0, max = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const Vec3 v = RandomUnit(rng);
      const OctCell c = OctahedralQuantize(v, bits);
      ASSERT_LE(c.s, (1u << bits) - 2);
      ASSERT_LE(c.t, (1u << bits) - 2);
      const Vec3 d = OctahedralDequantize(c, bits);
      ASSERT_NEAR(Norm(d), 1.0, 4e-16);
      const double a = Angle(v, d);
      sum += a;
      max = std::max(max, a);
      if (bits >= 4) {
        ASSERT_LE(a, OctahedralErrorBound(bits) * 1.01) << bits;
      }
    }
    std::printf("octahedral bits=%2d: mean %.5f deg, max %.5f deg, bound %.5f deg\n", bits,
                sum / n * 180 / M_PI, max * 180 / M_PI, OctahedralErrorBound(bits) * 180 / M_PI);
  }
}

TEST(OctahedralTest, AxesArePreservedExactly) {
  for (int bits = 2; bits <= 16; ++bits) {
    for (const Vec3& v : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0},
                          Vec3{0, 0, 1}, Vec3{0, 0, -1}}) {
      EXPECT_EQ(OctahedralDequantize(OctahedralQuantize(v, bits), bits), v) << bits;
    }
  }
  // spec §9.1 worked example: bits 3 (m = 6), s = 1, t = 5: (u, w) = (-4, 4),
  // z = -2 < 0, unfolded to (-2, 2, -2), divided by sqrt(12).
  const Vec3 d = OctahedralDequantize({1, 5}, 3);
  const double len = std::sqrt(12.0);
  EXPECT_EQ(d, (Vec3{-2 / len, 2 / len, -2 / len}));
}

class NormalSchemeTest : public ::testing::TestWithParam<NormalScheme> {};

struct Stats {
  double mean = 0, max = 0;
  size_t bytes = 0;
};

Stats RoundTrip(NormalScheme s, int bits, const std::vector<Vec3>& pos, const std::vector<Vec3>& nrm) {
  Stats st;
  std::vector<Vec3> enc_decoded;
  Result<Bytes> coded = EncodeNormals(s, bits, pos, nrm, &enc_decoded);
  EXPECT_TRUE(coded.ok()) << coded.status().ToString();
  if (!coded.ok()) return st;
  EXPECT_GE(coded->size(), (pos.size() + 7) / 8);
  Result<std::vector<Vec3>> got = DecodeNormals(s, bits, pos, *coded, 7);
  EXPECT_TRUE(got.ok()) << got.status().ToString();
  if (!got.ok()) return st;
  EXPECT_EQ(*got, enc_decoded);  // bit-exact, the encoder fits on these
  for (size_t i = 0; i < pos.size(); ++i) {
    EXPECT_NEAR(Norm((*got)[i]), 1.0, 4e-16);
    const double a = Angle(nrm[i], (*got)[i]);
    st.mean += a / pos.size();
    st.max = std::max(st.max, a);
  }
  st.bytes = coded->size();
  return st;
}

TEST_P(NormalSchemeTest, RoundTripAndAngularBoundOnShapes) {
  for (int bits : {2, 4, 6, 8, 10, 12, 16}) {
    for (int shape = 0; shape < 2; ++shape) {
      testing::Oriented o = shape ? testing::Torus(2000, testing::TestSeed())
                                  : testing::Sphere(2000, testing::TestSeed());
      // Decoded order of the set scheme, as the whole-file encoder uses it.
      const QuantizationGrid g{{-1.5, -1.5, -1.5}, {3, 3, 3}, 12};
      const MergedCells m = QuantizeAndMerge(o.points, g);
      std::vector<uint32_t> order;
      ASSERT_TRUE(EncodePositions(PositionScheme::kSet, 12, m.cells, &order).ok());
      std::vector<Vec3> pos, nrm;
      for (uint32_t k : order) {
        pos.push_back(DequantizePosition(m.cells[k], g));
        nrm.push_back(o.normals[m.members[k][0]]);
      }
      const Stats st = RoundTrip(GetParam(), bits, pos, nrm);
      if (GetParam() != NormalScheme::kPaper && bits >= 4) {
        EXPECT_LE(st.max, OctahedralErrorBound(bits) * 1.01);
      }
      if (shape == 1 && bits % 4 == 0) {
        std::printf("scheme %d bits %2d torus: %.2f bits/normal, mean %.4f deg, max %.4f deg\n",
                    int(GetParam()), bits, st.bytes * 8.0 / pos.size(), st.mean * 180 / M_PI,
                    st.max * 180 / M_PI);
      }
    }
  }
}

TEST_P(NormalSchemeTest, DegenerateInputsAndArguments) {
  const std::vector<Vec3> pos = {{0, 0, 0}, {0, 0, 0}, {1, 1, 1}};
  const std::vector<Vec3> nrm = {{0, 0, 0}, {0, 0, -5}, {1e-300, 0, 0}};
  RoundTrip(GetParam(), 8, pos, nrm);
  EXPECT_EQ(EncodeNormals(GetParam(), 1, pos, nrm, nullptr).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodeNormals(GetParam(), 17, pos, nrm, nullptr).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(EncodeNormals(GetParam(), 8, std::span(pos).first(2), nrm, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(DecodeNormals(GetParam(), 8, std::vector<Vec3>(100), Bytes(3, 0), 0).status().code(),
            ErrorCode::kCorrupt);
}

TEST_P(NormalSchemeTest, TruncationsAndBitFlipsFailCleanly) {
  const testing::Oriented o = testing::Torus(50, testing::TestSeed());
  Result<Bytes> coded = EncodeNormals(GetParam(), 10, o.points, o.normals, nullptr);
  ASSERT_TRUE(coded.ok());
  for (size_t len = 0; len <= coded->size(); ++len) {
    Result<std::vector<Vec3>> r =
        DecodeNormals(GetParam(), 10, o.points, ByteView(coded->data(), len), 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), o.points.size());
    }
  }
  for (size_t bit = 0; bit < coded->size() * 8; ++bit) {
    Bytes f = *coded;
    f[bit / 8] ^= uint8_t(1u << (bit % 8));
    Result<std::vector<Vec3>> r = DecodeNormals(GetParam(), 10, o.points, f, 0);
    if (r.ok()) {
      for (const Vec3& v : *r) ASSERT_NEAR(Norm(v), 1.0, 1e-15);
    } else {
      ASSERT_TRUE(r.status().code() == ErrorCode::kCorrupt ||
                  r.status().code() == ErrorCode::kTruncated);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, NormalSchemeTest,
                         ::testing::Values(NormalScheme::kPaper, NormalScheme::kOctahedral,
                                           NormalScheme::kPredicted));

}  // namespace
}  // namespace csrbf
