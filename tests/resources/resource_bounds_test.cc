// The decoder's resource guarantees (spec §11.3), measured:
// - memory: the heap high-water mark of DecodeFile + MakeImplicit (everything
//   a user needs to evaluate f) is at most 2,048 bytes per input byte plus
//   16 MiB, on valid files, on the largest claims the input size allows, and on
//   corruptions that reach the stream decoders behind valid checksums;
// - work: no input makes the decoder spin. Each adversarial decode runs under
//   a watchdog with a generous wall-clock limit (a hang fails the test instead
//   of stalling CI until CTest's timeout); the times are printed so the linear
//   growth with the input can be read off.
// - work (issue 14): counted, not timed: the neighbour rows of the normal
//   stream stay near linear in N for every kind of tie, the prediction's
//   pair search is bounded by its budget on coincident centers, and mesh
//   work by the resolution asked for.
// Links only the decoder-side modules, like the conformance suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "csrbf/container.h"
#include "csrbf/crc32c.h"
#include "csrbf/decoder.h"
#include "csrbf/mesh.h"
#include "csrbf/offsurface.h"
#include "csrbf/position_coder.h"
#include "codec/coef/coef_prediction.h"
#include "codec/geom/normal_neighbours.h"
#include "tests/common/forged_file.h"
#include "tests/resources/allocation_meter.h"

namespace csrbf {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// spec §11.3.
constexpr double kBytesPerInputByte = 2048;
constexpr double kConstantBytes = 16.0 * 1024 * 1024;
// spec §11.3, §10.13.2: what a coefficient-mode-4 file may add per point.
constexpr double kPredictedModeBytesPerPoint = 3072;
// No adversarial decode may take longer than this (a spin would be caught
// here). Release decodes of the largest inputs below take well under a second.
constexpr double kWatchdogSeconds = kSanitized ? 240 : 30;

struct Outcome {
  bool ok = false;
  std::string error;
  size_t peak_bytes = 0;
  double seconds = 0;
};

// Decodes `file` to an evaluable function, measuring the heap high-water mark
// above what was live before, under the watchdog.
Outcome MeasureDecode(const Bytes& file) {
  auto run = [&file]() {
    Outcome o;
    const size_t base = testing::ResetHeapPeak();
    const auto t0 = std::chrono::steady_clock::now();
    {
      auto d = DecodeFile(file);
      if (d.ok()) {
        auto f = d->MakeImplicit();
        o.ok = f.ok();
        if (f.ok()) (void)f->Value(d->positions[0]);
        else o.error = f.status().ToString();
      } else {
        o.error = d.status().ToString();
      }
    }
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.peak_bytes = testing::HeapPeak() - base;
    return o;
  };
  std::future<Outcome> fut = std::async(std::launch::async, run);
  if (fut.wait_for(std::chrono::duration<double>(kWatchdogSeconds)) != std::future_status::ready) {
    ADD_FAILURE() << "decode of a " << file.size() << "-byte input still running after "
                  << kWatchdogSeconds << " s: the decoder spins";
    std::fflush(nullptr);
    std::_Exit(1);  // the decoding thread cannot be stopped; end the process
  }
  return fut.get();
}

// `predicted_points`: N of a file in coefficient mode 4 (0 otherwise), whose
// prediction the bound also allows (spec §11.3).
void ExpectWithinBound(const Bytes& file, const std::string& what, uint32_t predicted_points = 0) {
  SCOPED_TRACE(what);
  const Outcome o = MeasureDecode(file);
  const double bound = kBytesPerInputByte * double(file.size()) + kConstantBytes +
                       kPredictedModeBytesPerPoint * double(predicted_points);
  std::printf("%-48s %9zu B in  %11zu B peak heap (%6.1f B/B)  %7.3f s  %s\n", what.c_str(),
              file.size(), o.peak_bytes, double(o.peak_bytes) / double(file.size()), o.seconds,
              o.ok ? "decoded" : o.error.substr(0, 60).c_str());
  EXPECT_LE(double(o.peak_bytes), bound) << "spec §11.3 memory bound exceeded";
  if (!o.ok) {
    EXPECT_FALSE(o.error.empty());
  }
}

Bytes ReadFileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), {});
}

std::vector<fs::path> ValidVectors() {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(CSRBF_SOURCE_DIR) / "spec" / "vectors" / "valid";
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csrbf") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Claim {
  uint32_t n;
  PositionScheme positions = PositionScheme::kSet;
  NormalScheme normals = NormalScheme::kPredicted;
  CoefficientMode coefficients = CoefficientMode::kLosslessPpm;
  OffSurfaceRule offsurface = OffSurfaceRule::kHalvings;
  uint8_t fill = 0;  // every stream byte; 0 = the minimal zero streams
  // true: POSN is a real, valid set of n cells on a sphere at V = 12, so the
  // hostile bytes reach the normal, halving and coefficient decoders with
  // all n points allocated (a garbage POSN mostly fails first).
  bool real_positions = false;
};

// A valid POSN payload for about n distinct cells on a sphere (V = 12); sets
// *count to the number of cells.
Bytes SpherePositions(uint32_t n, uint32_t* count) {
  static std::map<uint32_t, std::pair<Bytes, uint32_t>> cache;  // the encode is the slow part
  if (auto it = cache.find(n); it != cache.end()) {
    *count = it->second.second;
    return it->second.first;
  }
  std::vector<Vec3> pts;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (uint32_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    pts.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  const QuantizationGrid g{{-1, -1, -1}, {2, 2, 2}, 12};
  const MergedCells merged = QuantizeAndMerge(pts, g);
  *count = uint32_t(merged.cells.size());
  auto posn = EncodePositions(PositionScheme::kSet, 12, merged.cells, nullptr);
  EXPECT_TRUE(posn.ok()) << posn.status().ToString();
  cache[n] = {posn.ok() ? *posn : Bytes(), *count};
  return cache[n].first;
}

// A well-formed container claiming c.n points, each stream the minimum
// ceil(n/8) bytes (spec §3.4) of c.fill (mode 1 gets a valid length prefix
// so that zstd is reached): the largest claim that input size allows.
Bytes MaximalClaim(const Claim& c, std::mt19937* rng) {
  Header h;
  uint32_t n = c.n;
  Bytes posn;
  if (c.real_positions) posn = SpherePositions(c.n, &n);
  h.point_count = n;
  h.center_count = 2 * n;
  h.position_scheme = c.real_positions ? PositionScheme::kSet : c.positions;
  h.position_bits = c.real_positions ? 12 : 24;
  h.normal_scheme = c.normals;
  h.normal_bits = 16;
  h.sigma = 1;
  h.delta = 0.1;
  h.bbox_extent = {1, 1, 1};
  h.coefficient_mode = c.coefficients;
  h.coefficient_bits = (c.coefficients == CoefficientMode::kLossyUniform ||
                        c.coefficients == CoefficientMode::kLossyAdaptive)
                           ? 24
                           : 0;
  h.ppm_order = c.coefficients == CoefficientMode::kLosslessPpm ? 2 : 0;
  h.offsurface_rule = c.offsurface;
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  EXPECT_TRUE(w.WriteHeader(h).ok());
  const size_t len = (size_t(n) + 7) / 8;
  for (ChunkTag t : StreamOrder(h)) {
    if (c.real_positions && t == kTagPositions) {
      EXPECT_TRUE(w.WriteChunk(t, posn).ok());
      continue;
    }
    Bytes payload(len, c.fill);
    if (rng)
      for (uint8_t& b : payload) b = uint8_t((*rng)());
    // Mode 4: the largest valid iteration count, so that the prediction runs
    // (spec §10.13.1).
    if (t == kTagCoefficients && c.coefficients == CoefficientMode::kPredicted) payload[0] = 32;
    EXPECT_TRUE(w.WriteChunk(t, payload).ok());
  }
  EXPECT_TRUE(w.Finish().ok());
  return out;
}

std::string Describe(const Claim& c, const char* fill) {
  return "N=2^" + std::to_string(int(std::log2(c.n))) +
         (c.real_positions ? " posn-valid" : " pos" + std::to_string(int(c.positions))) +
         " norm" + std::to_string(int(c.normals)) + " coef" +
         std::to_string(int(c.coefficients)) + " offs" + std::to_string(int(c.offsurface)) + " " +
         fill;
}

TEST(ResourceBounds, ValidVectorsDecodeWithinTheMemoryBound) {
  const std::vector<fs::path> files = ValidVectors();
  if (files.empty()) GTEST_SKIP() << "no spec/vectors/valid";
  for (const fs::path& p : files) ExpectWithinBound(ReadFileBytes(p), p.filename().string());
}

TEST(ResourceBounds, LargestClaimsStayWithinMemoryAndTime) {
  std::mt19937 rng(20261214);
  std::vector<Claim> claims;
  for (uint32_t n : {1u << 12, 1u << 16, 1u << 20}) claims.push_back({n});
  const uint32_t big = 1u << 20;
  claims.push_back({big, PositionScheme::kPaper});
  claims.push_back({big, PositionScheme::kSet, NormalScheme::kPaper});
  claims.push_back({big, PositionScheme::kSet, NormalScheme::kOctahedral});
  for (CoefficientMode m : {CoefficientMode::kLosslessZstd, CoefficientMode::kLossyUniform,
                            CoefficientMode::kLossyAdaptive})
    claims.push_back({big, PositionScheme::kSet, NormalScheme::kPredicted, m});
  claims.push_back({big, PositionScheme::kSet, NormalScheme::kPredicted,
                    CoefficientMode::kLosslessPpm, OffSurfaceRule::kUniform});
  // Valid positions, hostile everything else: every later decoder runs on
  // the full N.
  for (NormalScheme s : {NormalScheme::kPaper, NormalScheme::kOctahedral, NormalScheme::kPredicted})
    for (CoefficientMode m : {CoefficientMode::kLosslessPpm, CoefficientMode::kLosslessZstd,
                              CoefficientMode::kLossyUniform, CoefficientMode::kLossyAdaptive})
      claims.push_back({1u << 16, PositionScheme::kSet, s, m, OffSurfaceRule::kHalvings, 0, true});
  claims.push_back({1u << 19, PositionScheme::kSet, NormalScheme::kPredicted,
                    CoefficientMode::kLossyAdaptive, OffSurfaceRule::kHalvings, 0, true});
  // Mode 4 behind valid positions: sigma = 1 on the unit sphere makes far
  // more pairs than the budget, which the search reaches and stops at
  // (spec §10.13.2), as well as zero normals in the paper scheme.
  for (NormalScheme s : {NormalScheme::kPaper, NormalScheme::kPredicted})
    for (uint32_t n : {1u << 12, 1u << 16})
      claims.push_back({n, PositionScheme::kSet, s, CoefficientMode::kPredicted,
                        OffSurfaceRule::kHalvings, 0, true});
  claims.push_back({1u << 20, PositionScheme::kSet, NormalScheme::kPredicted,
                    CoefficientMode::kPredicted});
  for (const Claim& c : claims) {
    const uint32_t predicted = c.coefficients == CoefficientMode::kPredicted ? c.n : 0;
    ExpectWithinBound(MaximalClaim(c, nullptr), Describe(c, "zeros"), predicted);
    Claim ff = c;
    ff.fill = 0xFF;
    ExpectWithinBound(MaximalClaim(ff, nullptr), Describe(c, "0xFF"), predicted);
    ExpectWithinBound(MaximalClaim(c, &rng), Describe(c, "random"), predicted);
  }
}

// Random damage to one stream of a real file, CRC repaired, so that the
// stream decoders (not the checksum) meet it.
TEST(ResourceBounds, CorruptionsBehindValidChecksumsStayWithinTheMemoryBound) {
  const std::vector<fs::path> files = ValidVectors();
  if (files.empty()) GTEST_SKIP() << "no spec/vectors/valid";
  std::mt19937 rng(1214);
  size_t worst = 0;
  int trials = 0;
  for (const fs::path& p : files) {
    const Bytes file = ReadFileBytes(p);
    std::vector<ChunkInfo> chunks = ListChunks(file).chunks;
    for (int trial = 0; trial < 60; ++trial) {
      Bytes bad = file;
      const ChunkInfo& c = chunks[rng() % chunks.size()];
      const size_t at = size_t(c.offset), len = LoadLE32(bad.data() + at + 4);
      if (len == 0) continue;
      for (int k = 0; k < 1 + int(rng() % 6); ++k)
        bad[at + kChunkHeaderSize + rng() % len] = uint8_t(rng());
      StoreLE32(bad.data() + at + kChunkHeaderSize + len,
                Crc32c(ByteView(bad.data() + at, kChunkHeaderSize + len)));
      const Outcome o = MeasureDecode(bad);
      worst = std::max(worst, size_t(double(o.peak_bytes) / double(bad.size())));
      EXPECT_LE(double(o.peak_bytes), kBytesPerInputByte * double(bad.size()) + kConstantBytes)
          << p.filename() << " trial " << trial;
      ++trials;
    }
  }
  std::printf("%d corrupted decodes, worst peak %zu heap bytes per input byte\n", trials, worst);
}

// ---------------------------------------------------------------- work
// Issue 14: work the positions, the header's floats and the coefficients can
// cause, counted (not timed): neighbour rows near linear in N for every kind
// of tie, the prediction's pair search bounded by its budget, and mesh and
// evaluation work bounded by what the caller asked for.

// Position sets that tie: coincident (a zero extent), clusters of coincident
// points, squared distances that underflow to 0, cells that collapse next to
// a huge bbox_min, and a coincident cluster inside a spread set.
std::vector<Vec3> TiedPositions(int kind, size_t n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> p(n);
  for (size_t i = 0; i < n; ++i) {
    switch (kind) {
      case 0: p[i] = {1, 2, 3}; break;
      case 1: p[i] = {double((*rng)() % 7), 0, double((*rng)() % 3)}; break;
      case 2: p[i] = {1e-300 * u(*rng), 1e-300 * u(*rng), 1e-300 * u(*rng)}; break;
      case 3: p[i] = {0x1p60 + 256.0 * double(i % 5), 0x1p60, 0x1p60}; break;
      default: p[i] = i % 2 ? Vec3{0.5, 0.5, 0.5} : Vec3{u(*rng), u(*rng), u(*rng)}; break;
    }
  }
  return p;
}

TEST(WorkBounds, NeighbourRowsAreNearLinearForEveryKindOfTie) {
  std::mt19937 rng(14);
  for (int kind = 0; kind < 5; ++kind) {
    double per_point_log[2] = {0, 0};
    int at = 0;
    for (size_t n : {size_t{1} << 14, size_t{1} << 17}) {
      const std::vector<Vec3> p = TiedPositions(kind, n, &rng);
      uint64_t work = 0;
      (void)geom::NearestNeighbours(p, 8, &work);
      per_point_log[at++] = double(work) / (double(n) * std::log2(double(n)));
      std::printf("ties %d, N = %7zu: %8.1f operations per point\n", kind, n, double(work) / double(n));
      // The quadratic search spent N / 2 per point: 65,536 at N = 2^17.
      EXPECT_LE(double(work), 64.0 * double(n) * std::log2(double(n))) << kind << " " << n;
    }
    // Eight times the points: at most a little more per point and level.
    EXPECT_LE(per_point_log[1], 2.0 * per_point_log[0] + 1.0) << kind;
  }
}

// Decoding files whose positions all coincide (the NORM stream's neighbour
// rows) stays within the memory bound and the watchdog at 2^18 points.
TEST(WorkBounds, CoincidentPositionFilesDecodeWithinTheBounds) {
  for (uint32_t n : {1u << 14, 1u << 18}) {
    testing::ForgeSpec s;
    s.header = testing::ForgeHeader({1, 2, 3}, {0, 0, 0}, 1, 0.5);
    s.cells = testing::CubeCells(n);
    const Bytes file = testing::ForgeFile(s);
    ASSERT_FALSE(file.empty());
    ExpectWithinBound(file, "zero extent, N = " + std::to_string(n));
    EXPECT_TRUE(MeasureDecode(file).ok);
  }
}

// spec §10.12.4: coincident centers make every candidate a pair; the pair
// budget of the payload ends the search, with the candidate tests bounded.
TEST(WorkBounds, PredictionOnCoincidentCentersIsBoundedByItsBudget) {
  for (uint32_t n : {1u << 12, 1u << 16}) {
    std::vector<Vec3> p(n, Vec3{0.25, 0.25, 0.25}), nn(n, Vec3{0, 0, 1});
    auto centers = BuildCenters(p, nn, 0.01);
    auto targets = BuildTargets(n, 0.01);
    ASSERT_TRUE(centers.ok() && targets.ok());
    const CoefficientGeometry g(*centers, *targets, Kernel::kC2, 1.0);
    const uint64_t payload = (2 * uint64_t{n} + 3) / 4;  // the smallest K >= 1 payload
    const uint64_t budget = kPredictionPairsPerByte * payload;
    uint64_t tests = 0;
    auto r = PredictCoefficients(g, n, 1, budget, nullptr, true, &tests);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kLimitExceeded);
    EXPECT_LE(tests, 64 * (budget + 2 * uint64_t{n}) + 2 * uint64_t{n}) << n;
    std::printf("coincident centers, N = %6u: %llu candidate tests for a budget of %llu pairs\n", n,
                (unsigned long long)tests, (unsigned long long)budget);
  }
}

// Mesh work is bounded by the resolution asked for, whatever the file: a
// sigma that spans the model (every evaluation tests all 2N centers) and
// coefficients that cancel (noise everywhere in the support) stay within
// the limits MeshLimitsFor derives from R, which grow as R^2.
TEST(WorkBounds, MeshWorkIsBoundedByTheResolution) {
  struct Case {
    const char* name;
    double sigma, delta;
  };
  for (const Case& c : {Case{"huge sigma", 2.5, 0.01}, Case{"cancelling", 0.3, 5e-324}}) {
    testing::ForgeSpec s;
    s.header = testing::ForgeHeader({-1, -1, -1}, {2, 2, 2}, c.sigma, c.delta);
    for (uint32_t i = 0; i < 1500; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / 1500, r = std::sqrt(1.0 - z * z), t = 2.39996 * i;
      s.cells.push_back({uint32_t(2047.5 + 2000 * r * std::cos(t)), uint32_t(2047.5 + 2000 * r * std::sin(t)),
                         uint32_t(2047.5 + 2000 * z)});
      s.normals.push_back({r * std::cos(t), r * std::sin(t), z});
    }
    const Bytes file = testing::ForgeFile(s);
    ASSERT_FALSE(file.empty());
    auto d = DecodeFile(file);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    auto f = d->MakeImplicit();
    ASSERT_TRUE(f.ok());
    for (int r : {16, 32, 48}) {
      MeshOptions mo;
      mo.resolution = r;
      const MeshLimits limits = MeshLimitsFor(mo);
      EXPECT_EQ(limits.center_tests, kMeshCenterTestsPerSquare * uint64_t(r) * uint64_t(r));
      MeshWork work;
      auto mesh = ExtractMesh(*f, d->positions, mo, &work);
      std::printf("%-10s R = %2d: %s, %8llu cells, %9llu evaluations, %11llu center tests\n", c.name, r,
                  mesh.ok() ? "meshed" : ErrorCodeName(mesh.status().code()).data(),
                  (unsigned long long)work.cells, (unsigned long long)work.evaluations,
                  (unsigned long long)work.center_tests);
      EXPECT_LE(work.cells, limits.cells);
      EXPECT_LE(work.center_tests, limits.center_tests + f->size());
      if (mesh.ok()) {
        EXPECT_LE(mesh->triangles.size(), limits.triangles);
      }
    }
  }
}

}  // namespace
}  // namespace csrbf
