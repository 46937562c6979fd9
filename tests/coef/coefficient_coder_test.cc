// Round trips, rejection and robustness of the COEF stream (spec §10).
#include "csrbf/coefficient_coder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tests/coef/coef_test_data.h"

namespace csrbf {
namespace {

using testing::AdversarialCoefficients;
using testing::SyntheticCoefficients;
using testing::TestSeed;

std::vector<uint32_t> Bits(const std::vector<float>& v) {
  std::vector<uint32_t> b(v.size());
  for (size_t i = 0; i < v.size(); ++i) b[i] = std::bit_cast<uint32_t>(v[i]);
  return b;
}

CoefficientCoding Ppm(int k) { return {CoefficientMode::kLosslessPpm, 0, k}; }
constexpr CoefficientCoding kZstd{CoefficientMode::kLosslessZstd, 0, 0};

void ExpectLosslessRoundTrip(const CoefficientCoding& c, const std::vector<float>& lambda) {
  std::vector<float> predicted;
  auto enc = EncodeCoefficients(c, lambda, {}, &predicted);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  EXPECT_EQ(Bits(predicted), Bits(lambda));
  auto dec = DecodeCoefficients(c, uint32_t(lambda.size() / 2), {}, *enc, 100);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(Bits(*dec), Bits(lambda));
}

TEST(CoefficientCoder, LosslessPpmEveryOrderSynthetic) {
  const auto lambda = SyntheticCoefficients(3000, TestSeed(1));
  for (int k = 0; k <= 8; ++k) {
    SCOPED_TRACE(k);
    ExpectLosslessRoundTrip(Ppm(k), lambda);
  }
}

TEST(CoefficientCoder, LosslessPpmBeatsRawOnSynthetic) {
  const auto lambda = SyntheticCoefficients(5000, TestSeed(2));
  auto enc = EncodeCoefficients(Ppm(1), lambda, {}, nullptr);
  ASSERT_TRUE(enc.ok());
  // Sign (~0.3 bit), exponent (~2 bits) and 4 mantissa bits are modelled;
  // the raw 19 bits bound the rate from below.
  const double bpc = 8.0 * enc->size() / lambda.size();
  EXPECT_LT(bpc, 26.0);
  EXPECT_GT(bpc, 19.0);
}

TEST(CoefficientCoder, LosslessAdversarial) {
  const auto lambda = AdversarialCoefficients();
  for (auto c : {Ppm(0), Ppm(2), Ppm(8), kZstd}) ExpectLosslessRoundTrip(c, lambda);
}

TEST(CoefficientCoder, LosslessAllEqualAndTiny) {
  for (size_t n : {size_t{1}, size_t{2}, size_t{1000}}) {
    for (float x : {0.0f, -0.0f, 1.5e-3f, -FLT_MAX}) {
      const std::vector<float> lambda(2 * n, x);
      for (auto c : {Ppm(0), Ppm(3), kZstd}) ExpectLosslessRoundTrip(c, lambda);
    }
  }
}

TEST(CoefficientCoder, EmptyArray) {
  for (auto c : {Ppm(2), kZstd, CoefficientCoding{CoefficientMode::kLossyUniform, 12, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 12, 0}}) {
    auto enc = EncodeCoefficients(c, {}, {}, nullptr);
    ASSERT_TRUE(enc.ok());
    auto dec = DecodeCoefficients(c, 0, {}, *enc, 0);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_TRUE(dec->empty());
  }
}

TEST(CoefficientCoder, RejectsNanAndInf) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    std::vector<float> lambda(10, 1.0f);
    lambda[7] = bad;
    for (auto c : {Ppm(1), kZstd, CoefficientCoding{CoefficientMode::kLossyUniform, 12, 0}}) {
      auto enc = EncodeCoefficients(c, lambda, {}, nullptr);
      ASSERT_FALSE(enc.ok());
      EXPECT_EQ(enc.status().code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(enc.status().message().find("coefficient 7"), std::string::npos);
    }
  }
}

TEST(CoefficientCoder, RejectsBadParameters) {
  const std::vector<float> lambda(4, 1.0f);
  for (auto c : {Ppm(9), Ppm(-1), CoefficientCoding{CoefficientMode::kLosslessPpm, 12, 0},
                 CoefficientCoding{CoefficientMode::kLossyUniform, 1, 0},
                 CoefficientCoding{CoefficientMode::kLossyUniform, 25, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 12, 2},
                 CoefficientCoding{CoefficientMode(7), 0, 0}}) {
    EXPECT_EQ(EncodeCoefficients(c, lambda, {}, nullptr).status().code(),
              ErrorCode::kInvalidArgument);
    EXPECT_EQ(DecodeCoefficients(c, 2, {}, Bytes(64, 0), 0).status().code(), ErrorCode::kCorrupt);
  }
  EXPECT_FALSE(EncodeCoefficients(Ppm(0), std::vector<float>(3, 1.0f), {}, nullptr).ok());
}

TEST(CoefficientCoder, PaddingRules) {
  const auto lambda = SyntheticCoefficients(200, TestSeed(3));
  for (auto c : {Ppm(2), kZstd, CoefficientCoding{CoefficientMode::kLossyUniform, 12, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 10, 0}}) {
    SCOPED_TRACE(int(c.mode));
    std::vector<float> expect;
    auto enc = EncodeCoefficients(c, lambda, {}, &expect);
    ASSERT_TRUE(enc.ok());
    Bytes padded = *enc;
    padded.resize(padded.size() + 37, 0);
    auto dec = DecodeCoefficients(c, 200, {}, padded, 0);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Bits(*dec), Bits(expect));
    padded.back() = 1;
    auto bad = DecodeCoefficients(c, 200, {}, padded, 1000);
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.status().code(), ErrorCode::kCorrupt);
    EXPECT_TRUE(bad.status().has_offset());
  }
  // spec §3.4: fewer than ceil(N/8) bytes is corrupt whatever they hold.
  auto small = DecodeCoefficients(Ppm(0), 1000, {}, Bytes(124, 0), 0);
  EXPECT_EQ(small.status().code(), ErrorCode::kCorrupt);
}

TEST(CoefficientCoder, ZstdRejectsWrongContentSize) {
  const auto lambda = SyntheticCoefficients(100, TestSeed(4));
  auto enc = EncodeCoefficients(kZstd, lambda, {}, nullptr);
  ASSERT_TRUE(enc.ok());
  // The same frame read as a stream of 99 or 101 points.
  EXPECT_EQ(DecodeCoefficients(kZstd, 99, {}, *enc, 0).status().code(), ErrorCode::kCorrupt);
  EXPECT_EQ(DecodeCoefficients(kZstd, 101, {}, *enc, 0).status().code(), ErrorCode::kCorrupt);
  // A length field longer than the payload.
  Bytes bad = *enc;
  bad[0] = 0xFF;
  bad[1] = 0xFF;
  EXPECT_EQ(DecodeCoefficients(kZstd, 100, {}, bad, 0).status().code(), ErrorCode::kTruncated);
}

// Every truncation and every single-bit flip of a small stream gives a clean
// error or a valid decode of the right size (spec §10.9); run under ASan/UBSan
// in CI to catch out-of-bounds reads.
TEST(CoefficientCoder, TruncationsAndBitFlips) {
  const auto lambda = SyntheticCoefficients(20, TestSeed(5));
  for (auto c : {Ppm(2), Ppm(8), kZstd, CoefficientCoding{CoefficientMode::kLossyUniform, 12, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 14, 0}}) {
    SCOPED_TRACE(int(c.mode));
    auto enc = EncodeCoefficients(c, lambda, {}, nullptr);
    ASSERT_TRUE(enc.ok());
    size_t failures = 0;
    for (size_t len = 0; len < enc->size(); ++len) {
      Bytes cut(enc->begin(), enc->begin() + len);
      auto dec = DecodeCoefficients(c, 20, {}, cut, 0);
      if (dec.ok()) {
        EXPECT_EQ(dec->size(), 40u);
      } else {
        ++failures;
        EXPECT_NE(dec.status().code(), ErrorCode::kOk);
      }
    }
    EXPECT_GT(failures, 0u);
    for (size_t bit = 0; bit < 8 * enc->size(); ++bit) {
      Bytes flipped = *enc;
      flipped[bit / 8] ^= uint8_t(1u << (bit % 8));
      auto dec = DecodeCoefficients(c, 20, {}, flipped, 0);
      if (dec.ok()) {
        ASSERT_EQ(dec->size(), 40u);
        for (float x : *dec) EXPECT_TRUE(std::isfinite(x));
      }
    }
  }
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

// spec §10.4.3: a long input with random exponents at k = 8 overflows the
// context pool several times; the decoder must restart at the same symbols.
TEST(CoefficientCoder, LongInputExercisesArenaRestart) {
  std::mt19937_64 rng(testing::TestSeed(6));
  std::vector<float> lambda(2 * 30000);
  for (auto& x : lambda) {
    const uint32_t u = uint32_t(rng());
    x = std::bit_cast<float>((u & 0x80000000u) | (uint32_t(rng() % 254) << 23) | (u & 0x7FFFFF));
  }
  ExpectLosslessRoundTrip(Ppm(8), lambda);
}

// spec §10.7: the uniform quantizer's bound and exact dequantization.
TEST(CoefficientCoder, LossyUniformBound) {
  const auto lambda = SyntheticCoefficients(2000, TestSeed(7));
  float lo = lambda[0], hi = lambda[0];
  for (float x : lambda) lo = std::min(lo, x), hi = std::max(hi, x);
  for (int b : {2, 8, 12, 16, 24}) {
    SCOPED_TRACE(b);
    const CoefficientCoding c{CoefficientMode::kLossyUniform, b, 0};
    std::vector<float> deq;
    auto enc = EncodeCoefficients(c, lambda, {}, &deq);
    ASSERT_TRUE(enc.ok());
    const double step = (double(hi) - double(lo)) / double((1u << b) - 1);
    for (size_t i = 0; i < lambda.size(); ++i) {
      // step/2 from the quantizer plus half a float32 ulp from the final rounding.
      ASSERT_LE(std::fabs(double(deq[i]) - double(lambda[i])),
                step / 2 * (1 + 1e-9) + std::ldexp(std::fabs(double(deq[i])), -24))
          << i;
    }
    auto dec = DecodeCoefficients(c, 2000, {}, *enc, 0);
    ASSERT_TRUE(dec.ok());
    EXPECT_EQ(Bits(*dec), Bits(deq));
    // The extremes are reconstructed exactly (q = 0 and q = 2^B - 1).
    EXPECT_EQ(*std::min_element(dec->begin(), dec->end()), lo);
  }
}

// spec §10.8: step 2^s with s = E - (B - 1); error <= 2^(s-1); values are
// exact multiples of 2^s.
TEST(CoefficientCoder, LossyAdaptiveBound) {
  const auto lambda = SyntheticCoefficients(2000, TestSeed(8));
  float m = 0;
  for (float x : lambda) m = std::max(m, std::fabs(x));
  int e = 0;
  std::frexp(m, &e);
  for (int b : {2, 8, 12, 16, 24}) {
    SCOPED_TRACE(b);
    const CoefficientCoding c{CoefficientMode::kLossyAdaptive, b, 0};
    std::vector<float> deq;
    auto enc = EncodeCoefficients(c, lambda, {}, &deq);
    ASSERT_TRUE(enc.ok());
    const double step = std::ldexp(1.0, e - (b - 1));
    for (size_t i = 0; i < lambda.size(); ++i) {
      const double err = std::fabs(double(deq[i]) - double(lambda[i]));
      ASSERT_LE(err, step / 2) << i;
      const double q = double(deq[i]) / step;
      ASSERT_EQ(q, std::floor(q)) << i;
    }
    auto dec = DecodeCoefficients(c, 2000, {}, *enc, 0);
    ASSERT_TRUE(dec.ok());
    EXPECT_EQ(Bits(*dec), Bits(deq));
  }
}

TEST(CoefficientCoder, LossyAdversarial) {
  const auto lambda = AdversarialCoefficients();
  for (auto mode : {CoefficientMode::kLossyUniform, CoefficientMode::kLossyAdaptive}) {
    for (int b : {2, 12, 24}) {
      const CoefficientCoding c{mode, b, 0};
      std::vector<float> deq;
      auto enc = EncodeCoefficients(c, lambda, {}, &deq);
      ASSERT_TRUE(enc.ok());
      for (float x : deq) ASSERT_TRUE(std::isfinite(x));
      auto dec = DecodeCoefficients(c, uint32_t(lambda.size() / 2), {}, *enc, 0);
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      EXPECT_EQ(Bits(*dec), Bits(deq));
    }
    // All equal, including all zero: the range is empty.
    for (float x : {0.0f, -2.5e-3f}) {
      const std::vector<float> same(64, x);
      std::vector<float> deq;
      auto enc = EncodeCoefficients({mode, 12, 0}, same, {}, &deq);
      ASSERT_TRUE(enc.ok());
      auto dec = DecodeCoefficients({mode, 12, 0}, 32, {}, *enc, 0);
      ASSERT_TRUE(dec.ok());
      EXPECT_EQ(Bits(*dec), Bits(deq));
      if (mode == CoefficientMode::kLossyUniform) {
        EXPECT_EQ(deq[5], x);
      }
      EXPECT_LE(std::fabs(deq[5] - x), std::fabs(x) / 2048);
    }
  }
}

TEST(CoefficientCoder, LossyRejectsBadParameters) {
  const auto lambda = SyntheticCoefficients(50, TestSeed(9));
  auto enc = EncodeCoefficients({CoefficientMode::kLossyUniform, 12, 0}, lambda, {}, nullptr);
  ASSERT_TRUE(enc.ok());
  Bytes bad = *enc;
  StoreLE32(bad.data(), 0x7FC00000u);  // min = NaN
  EXPECT_EQ(DecodeCoefficients({CoefficientMode::kLossyUniform, 12, 0}, 50, {}, bad, 0)
                .status().code(), ErrorCode::kCorrupt);
  bad = *enc;
  std::swap_ranges(bad.begin(), bad.begin() + 4, bad.begin() + 4);  // min > max
  EXPECT_EQ(DecodeCoefficients({CoefficientMode::kLossyUniform, 12, 0}, 50, {}, bad, 0)
                .status().code(), ErrorCode::kCorrupt);
  auto enc2 = EncodeCoefficients({CoefficientMode::kLossyAdaptive, 12, 0}, lambda, {}, nullptr);
  ASSERT_TRUE(enc2.ok());
  bad = *enc2;
  bad[0] = 117;  // s = 117 > 128 - B = 116
  bad[1] = 0x00;
  EXPECT_EQ(DecodeCoefficients({CoefficientMode::kLossyAdaptive, 12, 0}, 50, {}, bad, 0)
                .status().code(), ErrorCode::kCorrupt);
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

// Random payloads for every mode: a clean error or a finite decode of the
// right size, never a crash or a hang (spec §10.9). Run under ASan/UBSan.
TEST(CoefficientCoder, RandomPayloads) {
  std::mt19937_64 rng(testing::TestSeed(10));
  for (auto c : {Ppm(0), Ppm(1), Ppm(8), kZstd,
                 CoefficientCoding{CoefficientMode::kLossyUniform, 2, 0},
                 CoefficientCoding{CoefficientMode::kLossyUniform, 24, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 2, 0},
                 CoefficientCoding{CoefficientMode::kLossyAdaptive, 24, 0}}) {
    for (int trial = 0; trial < 200; ++trial) {
      const uint32_t n = uint32_t(rng() % 64);
      Bytes payload(size_t((n + 7) / 8) + rng() % 200);
      for (auto& b : payload) b = uint8_t(rng());
      if (c.mode == CoefficientMode::kLossyAdaptive && payload.size() >= 2) {
        payload[1] = 0;  // keep s in range half the time so the coder runs
        payload[0] = uint8_t(payload[0] % 100);
      }
      auto dec = DecodeCoefficients(c, n, {}, payload, 7);
      if (dec.ok()) {
        ASSERT_EQ(dec->size(), 2 * size_t{n});
        for (float x : *dec) ASSERT_TRUE(std::isfinite(x));
      } else {
        EXPECT_TRUE(dec.status().code() == ErrorCode::kCorrupt ||
                    dec.status().code() == ErrorCode::kTruncated)
            << dec.status().ToString();
      }
    }
  }
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

TEST(CoefficientCoder, AdaptiveBitsForMaxError) {
  const auto lambda = SyntheticCoefficients(1000, TestSeed(14));
  float m = 0;
  for (float x : lambda) m = std::max(m, std::fabs(x));
  for (double target : {1e-3, 1e-5, 1e-7, 3e-9}) {
    const int b = AdaptiveBitsForMaxError(lambda, target * m);
    ASSERT_GE(b, 2);
    ASSERT_LE(b, 24);
    std::vector<float> deq;
    ASSERT_TRUE(EncodeCoefficients({CoefficientMode::kLossyAdaptive, b, 0}, lambda, {}, &deq).ok());
    double err = 0;
    for (size_t i = 0; i < lambda.size(); ++i) {
      err = std::max(err, std::fabs(double(deq[i]) - double(lambda[i])));
    }
    if (b < 24) {
      EXPECT_LE(err, target * m);
      // Minimal: with one bit fewer the step doubles and the bound 2^(s-1)
      // exceeds the target.
      if (b > 2) {
        int e = 0;
        std::frexp(m, &e);
        EXPECT_GT(std::ldexp(1.0, e - (b - 2) - 1), target * m);
      }
    }
  }
  EXPECT_EQ(AdaptiveBitsForMaxError({}, 1.0), 2);
  EXPECT_EQ(AdaptiveBitsForMaxError(lambda, 0.0), 24);
}

}  // namespace
}  // namespace csrbf
