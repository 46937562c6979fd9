// Coefficient mode 4 (spec §10.13): the payload is K and zero padding, and
// both sides take lambda = the K-iteration prediction of spec §10.12.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "codec/coef/coef_prediction.h"
#include "csrbf/coefficient_coder.h"
#include "tests/coef/coef_test_data.h"

namespace csrbf {
namespace {

std::vector<uint32_t> Bits(const std::vector<float>& v) {
  std::vector<uint32_t> b(v.size());
  for (size_t i = 0; i < v.size(); ++i) b[i] = std::bit_cast<uint32_t>(v[i]);
  return b;
}

// A torus (ring radius 1, tube 0.4) sampled on an rings x sides grid with
// its analytic outward normals; positions rounded to 2^-20 so that the
// libm's last bit cannot change the geometry. sigma = 0.45 gives each center
// a few dozen neighbours, like the encoder's default support.
struct Torus : testing::PointSet {
  CoefficientGeometry geometry(double sigma = 0.45) const { return Geometry(sigma, 0.04); }
  uint32_t n() const { return uint32_t(positions.size()); }
};
Torus MakeTorus(int rings, int sides) {
  Torus t;
  auto q = [](double v) { return std::round(std::ldexp(v, 20)) / 1048576.0; };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) {
      const double u = 2 * 3.14159265358979323846 * i / rings;
      const double v = 2 * 3.14159265358979323846 * j / sides;
      const Vec3 nrm{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
      t.positions.push_back({q((1 + 0.4 * std::cos(v)) * std::cos(u)),
                             q((1 + 0.4 * std::cos(v)) * std::sin(u)), q(0.4 * std::sin(v))});
      t.normals.push_back(nrm);
      t.halvings.push_back(uint8_t((i + j) % 9 == 0));  // some halved partners (spec §5.3)
    }
  }
  return t;
}

CoefficientCoding Predicted(int iterations) {
  return {CoefficientMode::kPredicted, 0, 0, iterations};
}

// The payload's lambda in array order from a PredictCoefficients result.
std::vector<float> ArrayOrder(const std::vector<float>& interleaved, uint32_t n) {
  std::vector<float> out(interleaved.size());
  for (size_t t = 0; t < interleaved.size(); ++t) out[(t >> 1) + (t & 1) * n] = interleaved[t];
  return out;
}

// Encoder and decoder compute the same lambda bit for bit, and it is P[K]
// of spec §10.12 in array order (spec §10.13.1, step 4).
TEST(PredictedMode, RoundTripIsThePredictionBitForBit) {
  const Torus s = MakeTorus(24, 12);
  const std::vector<float> ignored(2 * s.n(), 0.5f);  // the mode stores no values
  for (int k : {1, 5, 16, 32}) {
    SCOPED_TRACE(k);
    std::vector<float> encoder_lambda;
    uint64_t pairs = 0;
    auto enc = EncodeCoefficients(Predicted(k), ignored, s.geometry(), &encoder_lambda, &pairs);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    // K, then the zero padding of spec §3.4 (ceil(N/8) bytes in all).
    ASSERT_EQ(enc->size(), (s.n() + 7) / 8);
    EXPECT_EQ((*enc)[0], k);
    for (size_t i = 1; i < enc->size(); ++i) EXPECT_EQ((*enc)[i], 0);
    auto dec = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), *enc, 0);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Bits(*dec), Bits(encoder_lambda));
    uint64_t direct_pairs = 0;
    auto p = PredictCoefficients(s.geometry(), s.n(), k, ~uint64_t{0} >> 8, &direct_pairs);
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(Bits(*dec), Bits(ArrayOrder(*p, s.n())));
    EXPECT_EQ(pairs, direct_pairs);
    EXPECT_GT(pairs, 10u * s.n());
    for (float x : *dec) EXPECT_TRUE(std::isfinite(x));
  }
}

// The default iteration count is written when none is given, and longer
// padding is accepted.
TEST(PredictedMode, DefaultIterationsAndLongerPadding) {
  const Torus s = MakeTorus(16, 8);
  auto enc = EncodeCoefficients(Predicted(-1), std::vector<float>(2 * s.n()), s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  EXPECT_EQ((*enc)[0], kDefaultPredictedModeIterations);
  Bytes longer = *enc;
  longer.resize(longer.size() + 100, 0);
  auto a = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), *enc, 0);
  auto b = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), longer, 0);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(Bits(*a), Bits(*b));
}

// More iterations come closer to the fit: the residual of Phi lambda = d
// falls, measured as the mean relative distance to a 32-iteration lambda.
TEST(PredictedMode, MoreIterationsApproachTheFit) {
  const Torus s = MakeTorus(30, 12);
  auto ref = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(),
                                *EncodeCoefficients(Predicted(32), std::vector<float>(2 * s.n()),
                                                    s.geometry(), nullptr),
                                0);
  ASSERT_TRUE(ref.ok());
  double previous = 1e300;
  for (int k : {2, 8, 16}) {
    auto enc = EncodeCoefficients(Predicted(k), std::vector<float>(2 * s.n()), s.geometry(), nullptr);
    ASSERT_TRUE(enc.ok());
    auto dec = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), *enc, 0);
    ASSERT_TRUE(dec.ok());
    double num = 0, den = 0;
    for (size_t i = 0; i < dec->size(); ++i) {
      num += std::pow(double((*dec)[i]) - double((*ref)[i]), 2);
      den += std::pow(double((*ref)[i]), 2);
    }
    const double rel = std::sqrt(num / den);
    EXPECT_LT(rel, previous) << k;
    previous = rel;
  }
}

// spec §10.13.1: the checks and their error codes and offsets.
TEST(PredictedMode, RejectsImpossibleStreams) {
  const Torus s = MakeTorus(16, 8);
  auto enc = EncodeCoefficients(Predicted(12), std::vector<float>(2 * s.n()), s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  for (uint8_t k : {uint8_t(0), uint8_t(33), uint8_t(255)}) {
    Bytes bad = *enc;
    bad[0] = k;
    auto d = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), bad, 40);
    EXPECT_EQ(d.status().code(), ErrorCode::kCorrupt) << int(k);
    EXPECT_EQ(d.status().offset(), 40u);
  }
  Bytes padding = *enc;
  padding[5] = 1;
  auto p = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), padding, 40);
  EXPECT_EQ(p.status().code(), ErrorCode::kCorrupt);
  EXPECT_EQ(p.status().offset(), 45u);
  // Geometry missing or invalid.
  EXPECT_EQ(DecodeCoefficients(Predicted(-1), s.n(), {}, *enc, 0).status().code(),
            ErrorCode::kCorrupt);
  EXPECT_EQ(DecodeCoefficients(Predicted(-1), s.n(), s.geometry(NAN), *enc, 0).status().code(),
            ErrorCode::kCorrupt);
  // Below the minimum stream size of spec §3.4.
  EXPECT_EQ(DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), Bytes{12}, 0).status().code(),
            ErrorCode::kCorrupt);
  // The header fields of the mode (spec §4.3).
  EXPECT_FALSE(ValidateCoefficientCoding({CoefficientMode::kPredicted, 8, 0}).ok());
  EXPECT_FALSE(ValidateCoefficientCoding({CoefficientMode::kPredicted, 0, 1}).ok());
  EXPECT_FALSE(ValidateCoefficientCoding(Predicted(0)).ok());
  EXPECT_FALSE(ValidateCoefficientCoding(Predicted(33)).ok());
  EXPECT_TRUE(ValidateCoefficientCoding(Predicted(-1)).ok());
  // The encoder needs the geometry.
  EXPECT_EQ(EncodeCoefficients(Predicted(8), std::vector<float>(2 * s.n()),
                               CoefficientGeometry(), nullptr)
                .status()
                .code(),
            ErrorCode::kInvalidArgument);
}

// spec §10.13.2: more than 96 pairs per coefficient is kLimitExceeded, on
// both sides; a support spanning the whole model (every center a neighbour
// of every other: 2N^2 pairs) stops at the budget, so 20,000 points end
// quickly instead of storing 8 x 10^8 pairs.
TEST(PredictedMode, PairBudgetIsPaidByThePointCount) {
  const Torus small = MakeTorus(40, 20);
  // Just inside and just outside the budget: a sigma with at most 96 pairs
  // per coefficient encodes, one far wider does not.
  uint64_t pairs = 0;
  auto ok = EncodeCoefficients(Predicted(4), std::vector<float>(2 * small.n()), small.geometry(),
                               nullptr, &pairs);
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_LE(pairs, kPredictedModePairsPerCoefficient * 2 * small.n());
  auto wide = EncodeCoefficients(Predicted(4), std::vector<float>(2 * small.n()),
                                 small.geometry(1.5), nullptr);
  EXPECT_EQ(wide.status().code(), ErrorCode::kLimitExceeded);
  auto dec_wide = DecodeCoefficients(Predicted(-1), small.n(), small.geometry(1.5), *ok, 9);
  EXPECT_EQ(dec_wide.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_EQ(dec_wide.status().offset(), 9u);

  const Torus big = MakeTorus(200, 100);
  Bytes payload{32};
  payload.resize((big.n() + 7) / 8, 0);
  auto dec = DecodeCoefficients(Predicted(-1), big.n(), big.geometry(100.0), payload, 0);
  EXPECT_EQ(dec.status().code(), ErrorCode::kLimitExceeded);
}

// Every truncation and every single-bit flip of a mode-4 payload is either
// rejected with kCorrupt or is another valid K (the payload has no
// redundancy there), which decodes to finite values.
TEST(PredictedMode, TruncationsAndBitFlips) {
  const Torus s = MakeTorus(16, 8);
  auto enc = EncodeCoefficients(Predicted(16), std::vector<float>(2 * s.n()), s.geometry(), nullptr);
  ASSERT_TRUE(enc.ok());
  for (size_t len = 0; len < enc->size(); ++len) {
    Bytes cut(enc->begin(), enc->begin() + len);
    auto d = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), cut, 0);
    EXPECT_EQ(d.status().code(), ErrorCode::kCorrupt) << len;  // below ceil(N/8), spec §3.4
  }
  for (size_t bit = 0; bit < 8 * enc->size(); ++bit) {
    Bytes flipped = *enc;
    flipped[bit / 8] ^= uint8_t(1u << (bit % 8));
    auto d = DecodeCoefficients(Predicted(-1), s.n(), s.geometry(), flipped, 0);
    const bool valid_k = bit < 8 && flipped[0] >= 1 && flipped[0] <= 32;
    if (valid_k) {
      ASSERT_TRUE(d.ok()) << bit;
      for (float x : *d) EXPECT_TRUE(std::isfinite(x));
    } else {
      EXPECT_EQ(d.status().code(), ErrorCode::kCorrupt) << bit;
    }
  }
}

}  // namespace
}  // namespace csrbf
