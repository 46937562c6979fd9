// Coefficient mode 4 end to end (spec §10.13): the encoder measures the
// function the decoder will compute, the surface stays as good as the
// stored coefficients' on generated shapes, a support too wide for the
// mode falls back to mode 3, and hostile files fail cleanly and quickly.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>

#include "csrbf/container.h"
#include "csrbf/crc32c.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/psnr.h"
#include "tools/common/ply_input.h"

namespace csrbf {
namespace {

tools::InputCloud Builtin(const char* name) {
  auto c = tools::LoadPointCloud(std::string("builtin:") + name);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

// The interpolating fit, which the predicted mode's decoder reproduces: the
// stored fit it is compared with is the same fit.
EncodeOptions Options(uint32_t points, CoefficientCoding coefficients) {
  EncodeOptions o;
  o.fit = FitMethod::kInterpolate;
  o.target_points = points;
  o.coefficients = coefficients;
  return o;
}

constexpr CoefficientCoding kPredicted16{CoefficientMode::kPredicted, 0, 0, 16};
constexpr CoefficientCoding kStored{CoefficientMode::kLossyAdaptive, 16, 0};

// The PSNR the encoder reports is reproduced bit for bit from the file: the
// decoder's lambda is the encoder's P[K].
TEST(PredictedModeFile, DecodedFunctionIsTheEncodersFunction) {
  const auto torus = Builtin("torus");
  EncodeReport rep;
  auto file = Encode(torus.positions, torus.normals, Options(1500, kPredicted16), &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(rep.coefficients.mode, CoefficientMode::kPredicted);
  EXPECT_TRUE(rep.coefficient_fallback.empty());
  EXPECT_GT(rep.prediction_pairs, 0u);
  // Only K and the padding of spec §3.4.
  EXPECT_EQ(rep.coefficient_bytes, (rep.points + 7) / 8);
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->header.coefficient_mode, CoefficientMode::kPredicted);
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  const QualityReport q =
      MeasureQuality(*f, torus.positions, BoundingBoxDiagonal(torus.positions), {});
  EXPECT_EQ(q.psnr_db, rep.psnr_db);
}

// On generated shapes with known surfaces, 16 iterations of the prediction
// lose at most 0.2 dB against the stored fit (mode 3, B = 16) and make the
// file smaller by about the coefficients' share.
TEST(PredictedModeFile, QualityStaysNearTheStoredFit) {
  for (const char* shape : {"torus", "sphere"}) {
    SCOPED_TRACE(shape);
    const auto cloud = Builtin(shape);
    for (uint32_t points : {400u, 2000u}) {
      SCOPED_TRACE(points);
      EncodeReport stored, predicted;
      auto a = Encode(cloud.positions, cloud.normals, Options(points, kStored), &stored);
      auto b = Encode(cloud.positions, cloud.normals, Options(points, kPredicted16), &predicted);
      ASSERT_TRUE(a.ok() && b.ok());
      EXPECT_EQ(predicted.coefficients.mode, CoefficientMode::kPredicted);
      EXPECT_GT(predicted.psnr_db, stored.psnr_db - 0.2)
          << predicted.psnr_db << " vs " << stored.psnr_db;
      EXPECT_LT(predicted.file_bytes + stored.coefficient_bytes / 2, stored.file_bytes);
    }
  }
}

// spec §10.13.2: a support with more than 96 pairs per coefficient cannot be
// predicted; the encoder writes mode 3 instead, says so, and the file
// decodes to what it measured.
TEST(PredictedModeFile, WideSupportFallsBackToStoredCoefficients) {
  const auto torus = Builtin("torus");
  EncodeOptions o = Options(800, kPredicted16);
  o.beta = 4;
  EncodeReport rep;
  auto file = Encode(torus.positions, torus.normals, o, &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(rep.coefficients, kPredictedModeFallback);
  EXPECT_NE(rep.coefficient_fallback.find("pairs per coefficient"), std::string::npos)
      << rep.coefficient_fallback;
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->header.coefficient_mode, CoefficientMode::kLossyAdaptive);
  EXPECT_EQ(dec->header.coefficient_bits, 16);
}

// The HEAD payload's offset in a file (spec §2.1, §3.1).
constexpr size_t kHeadPayload = kPreambleSize + kChunkHeaderSize;

void RewriteHeadCrc(Bytes* b) {
  const uint32_t len = LoadLE32(b->data() + kPreambleSize + 4);
  StoreLE32(b->data() + kHeadPayload + len,
            Crc32c(ByteView(b->data() + kPreambleSize, kChunkHeaderSize + len)));
}

// A mode-4 file whose sigma spans the whole model (every center a neighbour
// of every other, 2N^2 pairs) stops at the budget with kLimitExceeded
// instead of storing 3 x 10^7 pairs; the same file with its sigma left
// alone decodes.
TEST(PredictedModeFile, SigmaSpanningTheModelIsALimitNotAHang) {
  const auto sphere = Builtin("sphere");
  EncodeOptions o = Options(4000, kPredicted16);
  o.measure_quality = false;
  auto file = Encode(sphere.positions, sphere.normals, o, nullptr);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  ASSERT_TRUE(DecodeFile(*file).ok());
  Bytes wide = *file;
  const double sigma = 100.0;  // the sphere's diameter is 2
  const uint64_t bits = std::bit_cast<uint64_t>(sigma);
  for (int k = 0; k < 8; ++k) wide[kHeadPayload + 32 + k] = uint8_t(bits >> (8 * k));
  RewriteHeadCrc(&wide);
  auto d = DecodeFile(wide);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), ErrorCode::kLimitExceeded) << d.status().ToString();
}

// Every truncation of a mode-4 file and every bit flip behind a valid CRC
// in its COEF payload is a clean error or a valid decode (another K).
TEST(PredictedModeFile, TruncationsAndCoefficientBitFlips) {
  const auto torus = Builtin("torus");
  EncodeOptions o = Options(200, kPredicted16);
  o.measure_quality = false;
  auto file = Encode(torus.positions, torus.normals, o, nullptr);
  ASSERT_TRUE(file.ok());
  for (size_t len = 0; len < file->size(); ++len) {
    auto d = DecodeFile(ByteView(file->data(), len));
    EXPECT_FALSE(d.ok()) << len;
  }
  const ContainerSummary list = ListChunks(*file);
  const ChunkInfo* coef = nullptr;
  for (const ChunkInfo& c : list.chunks)
    if (c.tag == kTagCoefficients) coef = &c;
  ASSERT_NE(coef, nullptr);
  const size_t at = size_t(coef->offset), len = LoadLE32(file->data() + at + 4);
  for (size_t bit = 0; bit < 8 * len; ++bit) {
    Bytes bad = *file;
    bad[at + kChunkHeaderSize + bit / 8] ^= uint8_t(1u << (bit % 8));
    StoreLE32(bad.data() + at + kChunkHeaderSize + len,
              Crc32c(ByteView(bad.data() + at, kChunkHeaderSize + len)));
    auto d = DecodeFile(bad);
    const uint8_t k = bad[at + kChunkHeaderSize];
    if (bit < 8 && k >= 1 && k <= 32) {
      EXPECT_TRUE(d.ok()) << bit;
    } else {
      ASSERT_FALSE(d.ok()) << bit;
      EXPECT_EQ(d.status().code(), ErrorCode::kCorrupt) << bit;
    }
  }
}

}  // namespace
}  // namespace csrbf
