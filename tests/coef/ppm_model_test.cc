// The PPM model on its own (spec §10.4): symbol round trips, equal final
// coder states, and the deterministic arena restart.
#include "codec/coef/ppm_model.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "codec/entropy/encode/range_encoder.h"
#include "codec/entropy/range_decoder.h"
#include "tests/coef/coef_test_data.h"

namespace csrbf {
namespace {

struct Coded {
  Bytes bytes;
  RangeCoderFinalState state;
  uint64_t restarts;
};

Coded EncodeAll(const std::vector<uint32_t>& syms, uint32_t alphabet, int order) {
  PpmModel m(alphabet, order, syms.size());
  RangeEncoder enc;
  for (size_t i = 0; i < syms.size(); ++i) m.Encode(enc, int(i & 1), syms[i]);
  Coded c{enc.Finish(), {}, m.restarts()};
  c.state = enc.final_state();
  return c;
}

void ExpectRoundTrip(const std::vector<uint32_t>& syms, uint32_t alphabet, int order,
                     uint64_t* restarts = nullptr) {
  const Coded c = EncodeAll(syms, alphabet, order);
  PpmModel m(alphabet, order, syms.size());
  RangeDecoder dec(c.bytes, 0, "test");
  for (size_t i = 0; i < syms.size(); ++i) {
    ASSERT_EQ(m.Decode(dec, int(i & 1)), syms[i]) << "symbol " << i;
  }
  ASSERT_TRUE(dec.Finish().ok()) << dec.Finish().ToString();
  EXPECT_EQ(dec.final_state(), c.state);
  EXPECT_EQ(m.restarts(), c.restarts);
  if (restarts) *restarts = c.restarts;
}

TEST(PpmModel, EmptySingleAndConstant) {
  ExpectRoundTrip({}, 512, 3);
  ExpectRoundTrip({7}, 512, 3);
  ExpectRoundTrip(std::vector<uint32_t>(5000, 300), 512, 2);
  // A constant stream costs almost nothing once learned.
  EXPECT_LT(EncodeAll(std::vector<uint32_t>(5000, 300), 512, 2).bytes.size(), 40u);
}

TEST(PpmModel, MaximumAlphabetEveryOrder) {
  std::mt19937_64 rng(testing::TestSeed(11));
  std::vector<uint32_t> syms(3000);
  for (auto& s : syms) s = uint32_t(rng() % kPpmMaxAlphabet);
  syms[0] = 0;
  syms[1] = kPpmMaxAlphabet - 1;
  for (int k = 0; k <= kPpmMaxOrder; ++k) ExpectRoundTrip(syms, kPpmMaxAlphabet, k);
  ExpectRoundTrip({0, 0, 0}, 1, 8);  // alphabet of one
}

TEST(PpmModel, SkewedSourceApproachesEntropy) {
  // Order-1 Markov source: s_t = s_{t-1} + 1 (mod 16) with probability 0.9.
  std::mt19937_64 rng(testing::TestSeed(12));
  std::vector<uint32_t> syms(20000);
  uint32_t s = 0;
  for (auto& x : syms) {
    s = (rng() % 10 == 0) ? uint32_t(rng() % 16) : (s + 1) % 16;
    x = s;
  }
  ExpectRoundTrip(syms, 512, 1);
  ExpectRoundTrip(syms, 512, 2);
  // Entropy ~0.9 bit/symbol given the previous one (vs 4 bits order 0); the
  // class in every context splits the statistics, costing a little learning.
  const double bps1 = 8.0 * EncodeAll(syms, 512, 1).bytes.size() / syms.size();
  const double bps0 = 8.0 * EncodeAll(syms, 512, 0).bytes.size() / syms.size();
  EXPECT_LT(bps1, 1.2);
  EXPECT_GT(bps0, 3.5);
}

TEST(PpmModel, ArenaRestartIsDeterministic) {
  // Random symbols at order 8 create ~9 contexts each, so the 2^16-context
  // pool fills every ~7,300 symbols.
  std::mt19937_64 rng(testing::TestSeed(13));
  std::vector<uint32_t> syms(40000);
  for (auto& x : syms) x = uint32_t(rng() % 512);
  uint64_t restarts = 0;
  ExpectRoundTrip(syms, 512, 8, &restarts);
  EXPECT_GE(restarts, 4u);
}

}  // namespace
}  // namespace csrbf
