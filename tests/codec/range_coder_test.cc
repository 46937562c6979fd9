// Range coder and models (spec §6): bit-exact round trips, final-state
// equality, termination, truncation and corruption.
#include "codec/entropy/encode/range_encoder.h"
#include "codec/entropy/range_decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

// One coded operation, so a random script can be replayed on the decoder.
struct Op {
  enum Kind { kBit, kSymbol, kRaw } kind;
  uint32_t model;  // index into the models of that kind; raw: bit count
  uint32_t value;
};

struct Script {
  std::vector<uint32_t> alphabets;
  int binary_models = 0;
  std::vector<Op> ops;
};

Bytes EncodeScript(const Script& s, RangeCoderFinalState* state) {
  RangeEncoder enc;
  std::vector<BinaryModel> bins(s.binary_models);
  std::vector<FrequencyModel> freqs;
  for (uint32_t a : s.alphabets) freqs.emplace_back(a);
  for (const Op& op : s.ops) {
    switch (op.kind) {
      case Op::kBit: enc.EncodeBit(bins[op.model], op.value); break;
      case Op::kSymbol: enc.EncodeSymbol(freqs[op.model], op.value); break;
      case Op::kRaw: enc.EncodeBits(op.value, op.model); break;
    }
  }
  Bytes out = enc.Finish();
  *state = enc.final_state();
  return out;
}

// Decodes the script's shape from `data`; returns decoded values.
std::vector<uint32_t> DecodeScript(const Script& s, ByteView data, Status* status,
                                   RangeCoderFinalState* state) {
  RangeDecoder dec(data, 100, "test");
  std::vector<BinaryModel> bins(s.binary_models);
  std::vector<FrequencyModel> freqs;
  for (uint32_t a : s.alphabets) freqs.emplace_back(a);
  std::vector<uint32_t> values;
  for (const Op& op : s.ops) {
    switch (op.kind) {
      case Op::kBit: values.push_back(dec.DecodeBit(bins[op.model])); break;
      case Op::kSymbol: values.push_back(dec.DecodeSymbol(freqs[op.model])); break;
      case Op::kRaw: values.push_back(dec.DecodeBits(op.model)); break;
    }
  }
  *status = dec.Finish();
  *state = dec.final_state();
  return values;
}

void ExpectRoundTrip(const Script& s, size_t* size_out = nullptr) {
  RangeCoderFinalState es, ds;
  Bytes coded = EncodeScript(s, &es);
  Status st;
  std::vector<uint32_t> got = DecodeScript(s, coded, &st, &ds);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_EQ(got.size(), s.ops.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], s.ops[i].value) << "op " << i;
  EXPECT_EQ(es, ds);
  // Zero padding after the coded bytes (spec §3.5) decodes identically.
  Bytes padded = coded;
  padded.resize(coded.size() + 37, 0);
  got = DecodeScript(s, padded, &st, &ds);
  ASSERT_TRUE(st.ok()) << st.ToString();
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], s.ops[i].value) << "op " << i;
  EXPECT_EQ(es, ds);
  if (size_out) *size_out = coded.size();
}

TEST(RangeCoderTest, EmptyStreamIsEmptyAndDecodes) {
  Script s;
  size_t size = 99;
  ExpectRoundTrip(s, &size);
  EXPECT_EQ(size, 0u);
}

TEST(RangeCoderTest, OneSymbolOfEveryKind) {
  for (uint32_t a : {1u, 2u, 3u, 255u, 4096u}) {
    for (uint32_t v : {0u, a / 2, a - 1}) {
      Script s;
      s.alphabets = {a};
      s.ops = {{Op::kSymbol, 0, v}};
      ExpectRoundTrip(s);
    }
  }
  for (uint32_t b : {0u, 1u}) {
    Script s;
    s.binary_models = 1;
    s.ops = {{Op::kBit, 0, b}};
    ExpectRoundTrip(s);
  }
  Script s;
  s.ops = {{Op::kRaw, 32, 0xDEADBEEFu}, {Op::kRaw, 1, 1}, {Op::kRaw, 0, 0}, {Op::kRaw, 17, 0x1FFFF}};
  ExpectRoundTrip(s);
}

TEST(RangeCoderTest, AlphabetOfOneCostsNothing) {
  Script s;
  s.alphabets = {1};
  for (int i = 0; i < 10000; ++i) s.ops.push_back({Op::kSymbol, 0, 0});
  size_t size = 99;
  ExpectRoundTrip(s, &size);
  EXPECT_EQ(size, 0u);
}

TEST(RangeCoderTest, RandomEveryAlphabetSizeUniformAndSkewed) {
  std::mt19937_64 rng(testing::TestSeed());
  for (uint32_t a = 1; a <= FrequencyModel::kMaxAlphabet; a = a < 40 ? a + 1 : a * 3 / 2) {
    for (int skew = 0; skew < 2; ++skew) {
      Script s;
      s.alphabets = {a, std::min<uint32_t>(a, 7)};
      s.binary_models = 3;
      std::geometric_distribution<uint32_t> geo(0.3);
      for (int i = 0; i < 3000; ++i) {
        const uint32_t k = rng() % 10;
        if (k < 6) {
          uint32_t v = skew ? std::min(geo(rng), a - 1) : uint32_t(rng() % a);
          s.ops.push_back({Op::kSymbol, 0, v});
        } else if (k < 7) {
          s.ops.push_back({Op::kSymbol, 1, uint32_t(rng() % std::min<uint32_t>(a, 7))});
        } else if (k < 9) {
          const uint32_t m = rng() % 3;
          const int bit = skew ? (rng() % 100 < 3) : int(rng() & 1);
          s.ops.push_back({Op::kBit, m, uint32_t(bit)});
        } else {
          const uint32_t n = rng() % 33;
          s.ops.push_back({Op::kRaw, n, uint32_t(rng() & (n == 32 ? ~0u : (1u << n) - 1))});
        }
      }
      SCOPED_TRACE(::testing::Message() << "alphabet " << a << " skew " << skew);
      ExpectRoundTrip(s);
    }
  }
}

TEST(RangeCoderTest, MaximumCountsForceRescaling) {
  // 200,000 symbols of one value drive every model into rescaling and to its
  // extreme probability; also the longest pending-0xFF runs.
  Script s;
  s.alphabets = {2, 4096};
  s.binary_models = 1;
  for (int i = 0; i < 200000; ++i) s.ops.push_back({Op::kSymbol, 0, 1});
  for (int i = 0; i < 100000; ++i) s.ops.push_back({Op::kSymbol, 1, 4095});
  for (int i = 0; i < 100000; ++i) s.ops.push_back({Op::kBit, 0, 1});
  for (int i = 0; i < 1000; ++i) s.ops.push_back({Op::kRaw, 16, 0xFFFF});
  ExpectRoundTrip(s);
}

TEST(RangeCoderTest, CompressionNearEntropy) {
  std::mt19937_64 rng(testing::TestSeed() + 1);
  Script s;
  s.binary_models = 1;
  const int n = 100000;
  for (int i = 0; i < n; ++i) s.ops.push_back({Op::kBit, 0, uint32_t(rng() % 100 < 10)});
  size_t size = 0;
  ExpectRoundTrip(s, &size);
  const double h = -(0.1 * std::log2(0.1) + 0.9 * std::log2(0.9));
  EXPECT_LT(size * 8.0, n * h * 1.03);
  EXPECT_GT(size * 8.0, n * h * 0.97);
}

TEST(RangeCoderTest, BinaryModelStaysInside) {
  BinaryModel m;
  for (int i = 0; i < 10000; ++i) m.Update(1);
  EXPECT_EQ(m.p0(), 71u);
  for (int i = 0; i < 10000; ++i) m.Update(0);
  EXPECT_EQ(m.p0(), 32697u);
}

TEST(RangeCoderTest, FrequencyModelRejectsBadParameters) {
  EXPECT_FALSE(FrequencyModel::Create(0).ok());
  EXPECT_FALSE(FrequencyModel::Create(FrequencyModel::kMaxAlphabet + 1).ok());
  EXPECT_FALSE(FrequencyModel::Create(4, 0).ok());
  EXPECT_FALSE(FrequencyModel::Create(4, 32, 1u << 17).ok());
  EXPECT_TRUE(FrequencyModel::Create(4, 32, 1u << 16).ok());
}

TEST(RangeCoderTest, TruncationAndBitFlipsNeverCrash) {
  std::mt19937_64 rng(testing::TestSeed() + 2);
  Script s;
  s.alphabets = {5};
  s.binary_models = 2;
  for (int i = 0; i < 400; ++i) {
    s.ops.push_back({Op::kSymbol, 0, uint32_t(rng() % 5)});
    s.ops.push_back({Op::kBit, uint32_t(i & 1), uint32_t(rng() % 4 == 0)});
  }
  RangeCoderFinalState es, ds;
  const Bytes coded = EncodeScript(s, &es);
  int errors = 0;
  for (size_t len = 0; len < coded.size(); ++len) {
    Status st;
    DecodeScript(s, ByteView(coded.data(), len), &st, &ds);
    if (!st.ok()) {
      ++errors;
      EXPECT_TRUE(st.code() == ErrorCode::kTruncated || st.code() == ErrorCode::kCorrupt);
      EXPECT_TRUE(st.has_offset());
      EXPECT_LE(st.offset(), 100 + len);
    }
  }
  // Cutting more than the 4 implicit bytes must be detected.
  EXPECT_GE(errors, static_cast<int>(coded.size()) - 4);
  for (size_t bit = 0; bit < coded.size() * 8; ++bit) {
    Bytes flipped = coded;
    flipped[bit / 8] ^= uint8_t(1u << (bit % 8));
    Status st;
    DecodeScript(s, flipped, &st, &ds);
    if (!st.ok()) {
      EXPECT_TRUE(st.code() == ErrorCode::kTruncated || st.code() == ErrorCode::kCorrupt);
    }
  }
}

TEST(RangeCoderTest, NonzeroTrailingByteIsCorrupt) {
  Script s;
  s.alphabets = {3};
  s.ops = {{Op::kSymbol, 0, 1}, {Op::kSymbol, 0, 2}};
  RangeCoderFinalState es, ds;
  Bytes coded = EncodeScript(s, &es);
  coded.resize(coded.size() + 8, 0);
  coded.back() = 1;
  Status st;
  DecodeScript(s, coded, &st, &ds);
  EXPECT_EQ(st.code(), ErrorCode::kCorrupt);
  EXPECT_EQ(st.offset(), 100 + coded.size() - 1);
}

TEST(RangeCoderTest, AllOnesInputIsCorrupt) {
  const Bytes ones(16, 0xFF);
  RangeDecoder dec(ones, 0, "test");
  EXPECT_FALSE(dec.ok());
  EXPECT_EQ(dec.status().code(), ErrorCode::kCorrupt);
}

}  // namespace
}  // namespace csrbf
