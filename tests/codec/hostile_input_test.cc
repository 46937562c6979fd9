// Random payloads through every stream decoder of spec §7-§9: each must end in
// a valid decode or a clean kCorrupt / kTruncated error, never a crash, a hang
// or an out-of-range value (run under ASan/UBSan in CI).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "csrbf/normal_coder.h"
#include "csrbf/offsurface_coder.h"
#include "csrbf/position_coder.h"
#include "tests/codec/test_seed.h"

namespace csrbf {
namespace {

Bytes Garbage(std::mt19937_64& rng, size_t n) {
  Bytes b(n);
  const int style = rng() % 3;  // uniform, mostly zero, mostly 0xFF
  for (auto& x : b) {
    x = uint8_t(rng());
    if (style == 1 && rng() % 8) x = 0;
    if (style == 2 && rng() % 8) x = 0xFF;
  }
  return b;
}

bool CleanError(const Status& s) {
  return s.code() == ErrorCode::kCorrupt || s.code() == ErrorCode::kTruncated;
}

TEST(HostileInputTest, PositionsRandomPayloads) {
  std::mt19937_64 rng(testing::TestSeed() + 10);
  for (int i = 0; i < 2000; ++i) {
    const Bytes g = Garbage(rng, 1 + rng() % 48);
    const int bits = 1 + rng() % 24;
    const uint32_t count = 1 + rng() % (8 * g.size());
    const PositionScheme s = rng() & 1 ? PositionScheme::kSet : PositionScheme::kPaper;
    Result<std::vector<Cell>> r = DecodePositions(s, bits, count, g, 500);
    if (r.ok()) {
      ASSERT_EQ(r->size(), count);
      for (const Cell& c : *r) ASSERT_LT(std::max({c.x, c.y, c.z}), 1u << bits);
    } else {
      ASSERT_TRUE(CleanError(r.status())) << r.status().ToString();
    }
  }
}

TEST(HostileInputTest, NormalsRandomPayloads) {
  std::mt19937_64 rng(testing::TestSeed() + 11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1500; ++i) {
    const Bytes g = Garbage(rng, 1 + rng() % 48);
    const size_t n = 1 + rng() % (8 * g.size());
    std::vector<Vec3> pos(n);
    for (auto& p : pos) p = {u(rng), u(rng), u(rng)};
    const NormalScheme s = static_cast<NormalScheme>(rng() % 3);
    const int bits = 2 + rng() % 15;
    Result<std::vector<Vec3>> r = DecodeNormals(s, bits, pos, g, 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), n);
      for (const Vec3& v : *r) ASSERT_NEAR(Norm(v), 1.0, 1e-15);
    } else {
      ASSERT_TRUE(CleanError(r.status())) << r.status().ToString();
    }
  }
}

TEST(HostileInputTest, HalvingsRandomPayloads) {
  std::mt19937_64 rng(testing::TestSeed() + 12);
  for (int i = 0; i < 2000; ++i) {
    const Bytes g = Garbage(rng, 1 + rng() % 48);
    const uint32_t count = 1 + rng() % (8 * g.size());
    Result<std::vector<uint8_t>> r = DecodeHalvings(count, g, 0);
    if (r.ok()) {
      ASSERT_EQ(r->size(), count);
      for (uint8_t h : *r) ASSERT_LE(h, 3);
    } else {
      ASSERT_TRUE(CleanError(r.status())) << r.status().ToString();
    }
  }
}

}  // namespace
}  // namespace csrbf
