// OFFS stream (spec §7).
#include "csrbf/offsurface_coder.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

TEST(OffsurfaceCoderTest, RoundTripsSkewedAndUniform) {
  std::mt19937_64 rng(testing::TestSeed());
  for (int skew = 0; skew < 2; ++skew) {
    for (size_t n : {1, 2, 7, 1000, 20000}) {
      std::vector<uint8_t> h(n);
      for (auto& v : h) v = skew ? (rng() % 50 == 0 ? 1 + rng() % 3 : 0) : rng() % 4;
      Result<Bytes> coded = EncodeHalvings(h);
      ASSERT_TRUE(coded.ok());
      ASSERT_GE(coded->size(), (n + 7) / 8);
      Result<std::vector<uint8_t>> got = DecodeHalvings(static_cast<uint32_t>(n), *coded, 0);
      ASSERT_TRUE(got.ok()) << got.status().ToString();
      EXPECT_EQ(*got, h);
    }
  }
  EXPECT_FALSE(EncodeHalvings(std::vector<uint8_t>{0, 4}).ok());
  EXPECT_FALSE(EncodeHalvings(std::vector<uint8_t>{}).ok());
}

TEST(OffsurfaceCoderTest, AllZeroIsTinyAndBitFlipsAreClean) {
  std::vector<uint8_t> h(8000, 0);
  h[100] = 2;
  Result<Bytes> coded = EncodeHalvings(h);
  ASSERT_TRUE(coded.ok());
  EXPECT_EQ(coded->size(), 1000u);  // padded to ceil(N/8); the coder needs far less
  for (size_t bit = 0; bit < 64 * 8; ++bit) {
    Bytes f = *coded;
    f[bit / 8] ^= uint8_t(1u << (bit % 8));
    Result<std::vector<uint8_t>> r = DecodeHalvings(8000, f, 0);
    if (r.ok()) {
      for (uint8_t v : *r) ASSERT_LE(v, 3);
    }
  }
  EXPECT_EQ(DecodeHalvings(8000, ByteView(coded->data(), 999), 0).status().code(),
            ErrorCode::kCorrupt);
}

}  // namespace
}  // namespace csrbf
