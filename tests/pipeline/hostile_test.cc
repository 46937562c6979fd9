// Hostile input for the whole decoder (issue "robustness", spec §11.3):
// random multi-byte corruptions, corruptions that keep every CRC valid (so
// they reach the stream decoders), and files that claim the largest counts
// the format allows on top of minimal, zero-filled streams. Each must end in
// a clean error or a valid decode; CTest's timeout catches a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "csrbf/container.h"
#include "csrbf/crc32c.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "tools/common/ply_input.h"

namespace csrbf {
namespace {

uint32_t Seed() {
  const char* s = std::getenv("CSRBF_SEED");
  uint32_t seed = s ? uint32_t(std::strtoul(s, nullptr, 10)) : 1214u;
  std::printf("CSRBF_SEED=%u\n", seed);
  return seed;
}

Bytes SmallFile() {
  auto torus = tools::LoadPointCloud("builtin:torus");
  EncodeOptions o;
  o.target_points = 150;
  auto f = Encode(torus->positions, torus->normals, o, nullptr);
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  return *f;
}

// A decode either fails with a message or yields a usable, finite function.
void ExpectCleanOutcome(ByteView file, const std::string& what) {
  auto d = DecodeFile(file);
  if (!d.ok()) {
    EXPECT_NE(d.status().code(), ErrorCode::kOk) << what;
    EXPECT_FALSE(d.status().message().empty()) << what;
    return;
  }
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok()) << what << ": " << f.status().ToString();
  for (const Vec3& c : d->centers)
    ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) << what;
  EXPECT_TRUE(std::isfinite(f->Value(d->positions[0]))) << what;
}

// Offsets of every chunk's tag, in file order.
std::vector<size_t> ChunkOffsets(const Bytes& file) {
  std::vector<size_t> out;
  for (const ChunkInfo& c : ListChunks(file).chunks) out.push_back(size_t(c.offset));
  return out;
}

void FixCrc(Bytes* b, size_t chunk) {
  uint32_t len = LoadLE32(b->data() + chunk + 4);
  StoreLE32(b->data() + chunk + kChunkHeaderSize + len,
            Crc32c(ByteView(b->data() + chunk, kChunkHeaderSize + len)));
}

TEST(Hostile, RandomMultiByteCorruptionsFailCleanly) {
  const Bytes file = SmallFile();
  std::mt19937 rng(Seed());
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes bad = file;
    const int n = 1 + int(rng() % 8);
    for (int k = 0; k < n; ++k) bad[rng() % bad.size()] = uint8_t(rng());
    ExpectCleanOutcome(bad, "trial " + std::to_string(trial));
  }
}

TEST(Hostile, CorruptionsBehindValidChecksumsFailCleanly) {
  const Bytes file = SmallFile();
  const std::vector<size_t> chunks = ChunkOffsets(file);
  ASSERT_GE(chunks.size(), 5u);
  std::mt19937 rng(Seed() + 1);
  int decoded = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes bad = file;
    // Damage one chunk's payload (HEAD included), then make its CRC right.
    const size_t c = chunks[rng() % (chunks.size() - 1)];  // not DONE (empty)
    const uint32_t len = LoadLE32(bad.data() + c + 4);
    if (len == 0) continue;
    const int n = 1 + int(rng() % 4);
    for (int k = 0; k < n; ++k) {
      uint8_t& byte = bad[c + kChunkHeaderSize + rng() % len];
      byte = (trial % 2) ? uint8_t(byte ^ (1u << (rng() % 8))) : uint8_t(rng());
    }
    FixCrc(&bad, c);
    ExpectCleanOutcome(bad, "trial " + std::to_string(trial));
    decoded += DecodeFile(bad).ok();
  }
  std::printf("%d of 3000 corrupted files still decoded (to a valid function)\n", decoded);
}

// A well-formed container claiming `n` points whose streams are the minimum
// ceil(n/8) zero bytes each: the largest claim the input size allows.
Bytes MaximalClaim(uint32_t n, PositionScheme scheme) {
  Header h;
  h.point_count = n;
  h.center_count = 2 * n;
  h.position_scheme = scheme;
  h.position_bits = 24;
  h.sigma = 1;
  h.delta = 0.1;
  h.bbox_extent = {1, 1, 1};
  h.coefficient_mode = CoefficientMode::kLossyUniform;
  h.coefficient_bits = 12;
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  EXPECT_TRUE(w.WriteHeader(h).ok());
  for (ChunkTag t : StreamOrder(h)) EXPECT_TRUE(w.WriteChunk(t, {}).ok());
  EXPECT_TRUE(w.Finish().ok());
  return out;
}

TEST(Hostile, LargestClaimsOnZeroStreamsAreBounded) {
  for (PositionScheme scheme : {PositionScheme::kSet, PositionScheme::kPaper}) {
    for (uint32_t n : {1u << 10, 1u << 16, 1u << 22}) {
      Bytes file = MaximalClaim(n, scheme);
      ExpectCleanOutcome(file, "N = " + std::to_string(n));
    }
  }
}

TEST(Hostile, CountAboveTheCallersLimitIsRejectedBeforeAllocation) {
  Bytes file = MaximalClaim(1u << 16, PositionScheme::kSet);
  DecodeOptions o;
  o.limits.max_points = 1000;
  auto d = DecodeFile(file, o);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace csrbf
