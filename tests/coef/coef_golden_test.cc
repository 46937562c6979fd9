// Golden COEF stream vectors (spec §10.10) in spec/vectors/streams/coef-*.
//
// The normal test run only reads them (CoefGolden.DecodeAll). To regenerate
// them deliberately, when the stream format changes on purpose:
//
//   build/coef/tools/coef_bench --dump_dir=/tmp/fitted --report_only --no_report
//   CSRBF_WRITE_COEF_VECTORS=1 CSRBF_COEF_FITTED=/tmp/fitted/coef500.f32
//     build/coef/tests/coef_tests --gtest_filter=CoefGolden.Write   (one line)
//
// (coef500.f32: the 1,000 float32 coefficients of a C2 fit of the bunny
// subsampled to 500 points, tools/bench/coef_data.h; it becomes the vector
// coef-ppm-k1-bunny500, whose expected values the fitted round-trip test
// below reuses.)
// then review `git diff --stat spec/vectors/streams` and note it in the spec's
// changelog. Each NAME.bin is a COEF payload; NAME.txt gives mode, bits,
// ppm_order and point_count, then `expect ok` with every decoded value as a
// hex bit pattern (`value <index> <hex>`), or `expect <error name>`.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "tests/coef/coef_test_data.h"

namespace csrbf {
namespace {

namespace fs = std::filesystem;

fs::path VectorDir() { return fs::path(CSRBF_SOURCE_DIR) / "spec" / "vectors" / "streams"; }

struct Vector {
  std::string name;
  CoefficientCoding coding;
  std::vector<float> lambda;
  size_t extra_padding = 0;
  // Applied to the payload after encoding, to make a must-fail vector.
  void (*damage)(Bytes*) = nullptr;
  uint32_t point_count_override = 0;
  std::string expect = "ok";
};

std::vector<float> FittedInput() {
  std::vector<float> v;
  if (const char* path = std::getenv("CSRBF_COEF_FITTED")) {
    std::ifstream in(path, std::ios::binary);
    float x;
    while (in.read(reinterpret_cast<char*>(&x), 4)) v.push_back(x);
  }
  return v;
}

std::vector<Vector> AllVectors() {
  const auto small = testing::SyntheticCoefficients(20, 20261214);
  const auto adv = testing::AdversarialCoefficients();
  const CoefficientCoding ppm0{CoefficientMode::kLosslessPpm, 0, 0};
  const CoefficientCoding ppm2{CoefficientMode::kLosslessPpm, 0, 2};
  const CoefficientCoding ppm8{CoefficientMode::kLosslessPpm, 0, 8};
  const CoefficientCoding zstd{CoefficientMode::kLosslessZstd, 0, 0};
  const CoefficientCoding uni{CoefficientMode::kLossyUniform, 12, 0};
  const CoefficientCoding ada{CoefficientMode::kLossyAdaptive, 16, 0};
  std::vector<Vector> v;
  v.push_back({"coef-ppm-k0-20", ppm0, small});
  v.push_back({"coef-ppm-k2-20", ppm2, small});
  v.push_back({"coef-ppm-k8-adversarial", ppm8, adv});
  v.push_back({"coef-zstd-20", zstd, small});
  v.push_back({"coef-uniform-b12-20", uni, small});
  v.push_back({"coef-adaptive-b16-20", ada, small});
  v.push_back({"coef-ppm-k2-20-padded", ppm2, small, 16});
  v.push_back({"coef-ppm-k2-20-badpad", ppm2, small, 16, [](Bytes* b) { b->back() = 1; }, 0,
               "corrupt"});
  v.push_back({"coef-zstd-20-wrongcount", zstd, small, 0, nullptr, 21, "corrupt"});
  v.push_back({"coef-adaptive-b16-20-badstep", ada, small, 0,
               [](Bytes* b) { (*b)[0] = 113, (*b)[1] = 0; }, 0, "corrupt"});
  v.push_back({"coef-ppm-k2-20-truncated", ppm2, small, 0,
               [](Bytes* b) { b->resize(b->size() / 2); }, 0, "truncated"});
  v.push_back({"coef-ppm-k1-bunny500", {CoefficientMode::kLosslessPpm, 0, 1}, FittedInput()});
  return v;
}

std::string Hex(uint32_t u) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", u);
  return buf;
}

TEST(CoefGolden, Write) {
  if (!std::getenv("CSRBF_WRITE_COEF_VECTORS")) GTEST_SKIP() << "set CSRBF_WRITE_COEF_VECTORS=1";
  fs::create_directories(VectorDir());
  for (const Vector& v : AllVectors()) {
    if (v.lambda.empty()) {
      ADD_FAILURE() << v.name << ": no input (CSRBF_COEF_FITTED not set?)";
      continue;
    }
    std::vector<float> decoded;
    auto enc = EncodeCoefficients(v.coding, v.lambda, {}, &decoded);
    ASSERT_TRUE(enc.ok()) << v.name;
    Bytes payload = *enc;
    payload.resize(payload.size() + v.extra_padding, 0);
    if (v.damage) v.damage(&payload);
    const uint32_t n = v.point_count_override ? v.point_count_override : uint32_t(v.lambda.size() / 2);
    std::ofstream(VectorDir() / (v.name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(payload.data()), std::streamsize(payload.size()));
    std::ofstream t(VectorDir() / (v.name + ".txt"));
    t << "# COEF stream vector, spec §10.10. Decode " << v.name << ".bin with these header fields.\n"
      << "mode " << int(v.coding.mode) << "\nbits " << v.coding.bits << "\nppm_order "
      << v.coding.ppm_order << "\npoint_count " << n << "\nexpect " << v.expect << "\n";
    if (v.expect == "ok") {
      for (size_t i = 0; i < decoded.size(); ++i) {
        t << "value " << i << " " << Hex(std::bit_cast<uint32_t>(decoded[i])) << "\n";
      }
    }
  }
}

std::string ErrorName(ErrorCode c) {
  switch (c) {
    case ErrorCode::kTruncated: return "truncated";
    case ErrorCode::kCorrupt: return "corrupt";
    case ErrorCode::kLimitExceeded: return "limit-exceeded";
    default: return "other";
  }
}

struct Parsed {
  CoefficientCoding coding;
  uint32_t n = 0;
  std::string expect;
  std::vector<uint32_t> values;
  bool ok = false;
};

Parsed ParseTxt(const std::string& name) {
  Parsed p;
  std::ifstream t(VectorDir() / (name + ".txt"));
  if (!t) return p;
  std::string line;
  while (std::getline(t, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    int x = 0;
    if (key == "mode") ls >> x, p.coding.mode = CoefficientMode(x);
    if (key == "bits") ls >> p.coding.bits;
    if (key == "ppm_order") ls >> p.coding.ppm_order;
    if (key == "point_count") ls >> p.n;
    if (key == "expect") ls >> p.expect;
    if (key == "value") {
      size_t i;
      std::string hex;
      ls >> i >> hex;
      if (i != p.values.size()) return p;
      p.values.push_back(uint32_t(std::stoul(hex, nullptr, 16)));
    }
  }
  p.ok = true;
  return p;
}

TEST(CoefGolden, DecodeAll) {
  if (!fs::exists(VectorDir() / "coef-ppm-k2-20.txt")) GTEST_SKIP() << "no vectors";
  size_t checked = 0;
  for (const Vector& v : AllVectors()) {
    SCOPED_TRACE(v.name);
    const Parsed p = ParseTxt(v.name);
    ASSERT_TRUE(p.ok) << "missing or malformed " << v.name << ".txt";
    std::ifstream b(VectorDir() / (v.name + ".bin"), std::ios::binary);
    const Bytes payload((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    const CoefficientCoding c = p.coding;
    const uint32_t n = p.n;
    const std::string& expect = p.expect;
    const std::vector<uint32_t>& values = p.values;
    auto dec = DecodeCoefficients(c, n, {}, payload, 0);
    if (expect == "ok") {
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      ASSERT_EQ(dec->size(), values.size());
      ASSERT_EQ(values.size(), 2 * size_t{n});
      for (size_t i = 0; i < values.size(); ++i) {
        ASSERT_EQ(std::bit_cast<uint32_t>((*dec)[i]), values[i]) << "value " << i;
      }
    } else {
      ASSERT_FALSE(dec.ok());
      EXPECT_EQ(ErrorName(dec.status().code()), expect) << dec.status().ToString();
    }
    ++checked;
  }
  EXPECT_EQ(checked, AllVectors().size());
}

// Round trips of every mode on fitted coefficients (the bunny500 vector's
// expected values are the fitter's float32 output).
TEST(CoefGolden, FittedRoundTrips) {
  const Parsed p = ParseTxt("coef-ppm-k1-bunny500");
  if (!p.ok) GTEST_SKIP() << "no fitted vector";
  std::vector<float> lambda;
  for (uint32_t u : p.values) lambda.push_back(std::bit_cast<float>(u));
  ASSERT_EQ(lambda.size(), 1000u);
  for (const CoefficientCoding& c :
       {CoefficientCoding{CoefficientMode::kLosslessPpm, 0, 0},
        CoefficientCoding{CoefficientMode::kLosslessPpm, 0, 1},
        CoefficientCoding{CoefficientMode::kLosslessPpm, 0, 8},
        CoefficientCoding{CoefficientMode::kLosslessZstd, 0, 0},
        CoefficientCoding{CoefficientMode::kLossyUniform, 12, 0},
        CoefficientCoding{CoefficientMode::kLossyAdaptive, 16, 0}, DefaultCoefficientCoding(true),
        DefaultCoefficientCoding(false)}) {
    SCOPED_TRACE(int(c.mode));
    std::vector<float> predicted;
    auto enc = EncodeCoefficients(c, lambda, {}, &predicted);
    ASSERT_TRUE(enc.ok());
    auto dec = DecodeCoefficients(c, 500, {}, *enc, 0);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    for (size_t i = 0; i < lambda.size(); ++i) {
      ASSERT_EQ(std::bit_cast<uint32_t>((*dec)[i]), std::bit_cast<uint32_t>(predicted[i]));
    }
    if (c.mode == CoefficientMode::kLosslessPpm || c.mode == CoefficientMode::kLosslessZstd) {
      for (size_t i = 0; i < lambda.size(); ++i) {
        ASSERT_EQ(std::bit_cast<uint32_t>((*dec)[i]), p.values[i]);
      }
    }
    if (c.mode == CoefficientMode::kLosslessPpm) {
      // Even 1,000 fitted coefficients (little to learn from) code below 28
      // bits each (raw: 32; 26.7 at k = 1).
      EXPECT_LT(8.0 * double(enc->size()) / 1000.0, 28.0);
    }
  }
}

}  // namespace
}  // namespace csrbf
