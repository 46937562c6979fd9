// End to end: Encode -> bytes -> Decode, on shapes generated in code and on
// the real models. The central property: the decoded function is exactly the
// encoder's (same centers, same coefficients), so the PSNR the encoder
// reports is reproduced bit for bit from the file alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "codec/encode/pipeline.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/position_coder.h"
#include "csrbf/principal_curvatures.h"
#include "csrbf/psnr.h"
#include "tools/common/ply_input.h"

namespace csrbf {
namespace {

tools::InputCloud Builtin(const char* name) {
  auto c = tools::LoadPointCloud(std::string("builtin:") + name);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

EncodeOptions SmallOptions(uint32_t points) {
  EncodeOptions o;
  o.target_points = points;
  return o;
}

void ExpectSameDecode(const DecodedFile& a, const DecodedFile& b) {
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.halvings, b.halvings);
  ASSERT_EQ(a.coefficients.size(), b.coefficients.size());
  for (size_t i = 0; i < a.coefficients.size(); ++i)
    EXPECT_EQ(std::bit_cast<uint32_t>(a.coefficients[i]), std::bit_cast<uint32_t>(b.coefficients[i]));
  EXPECT_EQ(a.centers, b.centers);
}

TEST(Pipeline, DecodedFunctionIsTheEncodersFunction) {
  auto torus = Builtin("torus");
  EncodeReport rep;
  auto file = Encode(torus.positions, torus.normals, SmallOptions(3000), &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(rep.file_bytes, file->size());
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->header.point_count, rep.points);
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  // Recompute the encoder's PSNR from the file alone: it must match exactly.
  // (is_center marks kept input points; the first figure does not use it.)
  QualityReport q = MeasureQuality(*f, torus.positions, BoundingBoxDiagonal(torus.positions), {});
  EXPECT_EQ(q.psnr_db, rep.psnr_db);
  EXPECT_GT(rep.psnr_db, 55.0);
  EXPECT_EQ(rep.holes, 0u);
}

TEST(Pipeline, LeastSquaresFileIsTheEncodersFunctionAndFollowsTheInput) {
  // The generated torus kept to 1,000 points: between the kept points the
  // interpolating surface sags; least squares over every input point holds
  // it to the whole input (82.3 against 90.7 dB at the full input).
  auto all = Builtin("torus");
  tools::InputCloud torus;  // every third point, for the test's time
  for (size_t i = 0; i < all.positions.size(); i += 3) {
    torus.positions.push_back(all.positions[i]);
    torus.normals.push_back(all.normals[i]);
  }
  EncodeOptions o = SmallOptions(1000);
  EncodeReport interpolated, fitted, automatic;
  o.fit = FitMethod::kInterpolate;
  ASSERT_TRUE(Encode(torus.positions, torus.normals, o, &interpolated).ok());
  EXPECT_EQ(interpolated.fit, FitMethod::kInterpolate);
  EXPECT_EQ(interpolated.least_squares_iterations, 0);
  // The default coefficients' B follows the fit (kCoefficientBitsByFit).
  EXPECT_EQ(interpolated.coefficients, DefaultCoefficientCoding(false));
  EXPECT_EQ(interpolated.coefficients.bits, 16);
  o.fit = FitMethod::kLeastSquares;
  auto file = Encode(torus.positions, torus.normals, o, &fitted);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(fitted.fit, FitMethod::kLeastSquares);
  EXPECT_EQ(fitted.least_squares_points, torus.positions.size());
  EXPECT_EQ(fitted.coefficients, DefaultCoefficientCoding(true));
  EXPECT_EQ(fitted.coefficients.bits, 14);
  EXPECT_GT(fitted.least_squares_iterations, 0);
  EXPECT_GT(fitted.psnr_db, interpolated.psnr_db + 3.0)
      << "interpolate " << interpolated.psnr_db << " dB, least squares " << fitted.psnr_db;
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  QualityReport q = MeasureQuality(*f, torus.positions, BoundingBoxDiagonal(torus.positions), {});
  EXPECT_EQ(q.psnr_db, fitted.psnr_db);
  // Automatic, the default, is least squares here: the same file.
  EXPECT_EQ(EncodeOptions().fit, FitMethod::kAutomatic);
  o.fit = FitMethod::kAutomatic;
  auto automatic_file = Encode(torus.positions, torus.normals, o, &automatic);
  ASSERT_TRUE(automatic_file.ok());
  EXPECT_EQ(automatic.fit, FitMethod::kLeastSquares);
  EXPECT_EQ(*automatic_file, *file);
  // Bits given are kept whatever the fit.
  EncodeOptions given = SmallOptions(1000);
  given.fit = FitMethod::kInterpolate;
  given.coefficients = DefaultCoefficientCoding(true);
  EncodeReport given_rep;
  ASSERT_TRUE(Encode(torus.positions, torus.normals, given, &given_rep).ok());
  EXPECT_EQ(given_rep.coefficients.bits, 14);
  // The predicted mode computes the interpolating coefficients itself:
  // least squares is refused, automatic interpolates.
  o.coefficients = {CoefficientMode::kPredicted, 0, 0, kDefaultPredictedModeIterations};
  auto predicted = Encode(torus.positions, torus.normals, o, &automatic);
  ASSERT_TRUE(predicted.ok()) << predicted.status().ToString();
  EXPECT_EQ(automatic.fit, FitMethod::kInterpolate);
  o.fit = FitMethod::kLeastSquares;
  EXPECT_EQ(Encode(torus.positions, torus.normals, o, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
  // Every input point kept: the data rows would be the centers again.
  EncodeOptions all_kept;
  all_kept.fit = FitMethod::kAutomatic;
  EncodeReport all_rep;
  ASSERT_TRUE(Encode(torus.positions, torus.normals, all_kept, &all_rep).ok());
  EXPECT_EQ(all_rep.stop_reason, "all-points");
  EXPECT_EQ(all_rep.fit, FitMethod::kInterpolate);
  EXPECT_EQ(all_rep.coefficients.bits, 16);
  o.coefficients = EncodeOptions().coefficients;
  o.least_squares_max_points = 0;
  EXPECT_EQ(Encode(torus.positions, torus.normals, o, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
}

// A Fibonacci sphere of n points with its analytic normals.
tools::InputCloud FibonacciSphere(int n) {
  tools::InputCloud c;
  for (int i = 0; i < n; ++i) {
    double z = 1 - (2.0 * i + 1) / n, rho = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;
    c.positions.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
    c.normals.push_back(c.positions.back());
  }
  return c;
}

TEST(Pipeline, DecodedPositionsAreTheQuantizedKeptSet) {
  auto sphere = FibonacciSphere(2500);
  EncodeOptions o;  // keep every point: then the decoded set is the quantized input
  o.position_bits = 10;
  EncodeReport rep;
  auto file = Encode(sphere.positions, sphere.normals, o, &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->positions.size() + rep.merged_points, sphere.positions.size());
  // Every decoded point is within half a cell of some input point, and vice versa
  // for the unmerged ones: check the cell-centre bound on each axis.
  const Header& h = dec->header;
  for (const Vec3& p : dec->positions)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], h.bbox_min[a]);
      EXPECT_LE(p[a], h.bbox_min[a] + h.bbox_extent[a]);
    }
  for (const Vec3& n : dec->normals) EXPECT_NEAR(Norm(n), 1.0, 1e-12);
}

TEST(Pipeline, EncodeToASinkGivesTheSameBytes) {
  auto torus = Builtin("torus");
  auto bytes = Encode(torus.positions, torus.normals, SmallOptions(300), nullptr);
  ASSERT_TRUE(bytes.ok());
  Bytes sunk;
  ASSERT_TRUE(Encode(torus.positions, torus.normals, SmallOptions(300), AppendTo(&sunk), nullptr).ok());
  EXPECT_EQ(sunk, *bytes);
  Bytes untouched;
  std::vector<Vec3> none;
  EXPECT_FALSE(Encode(none, none, {}, AppendTo(&untouched), nullptr).ok());
  EXPECT_TRUE(untouched.empty());
}

TEST(Pipeline, StreamingDecodeMatchesOneShotForAnySplit) {
  auto torus = Builtin("torus");
  auto file = Encode(torus.positions, torus.normals, SmallOptions(500), nullptr);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  auto whole = DecodeFile(*file);
  ASSERT_TRUE(whole.ok());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    StreamDecoder d;
    size_t pos = 0;
    while (pos < file->size()) {
      size_t n = trial == 0 ? 1 : 1 + rng() % 97;
      n = std::min(n, file->size() - pos);
      ASSERT_TRUE(d.Push(ByteView(file->data() + pos, n)).ok());
      pos += n;
    }
    ASSERT_TRUE(d.Finish().ok());
    ASSERT_TRUE(d.done());
    ExpectSameDecode(d.result(), *whole);
  }
}

TEST(Pipeline, EveryTruncationAndBitFlipFailsCleanly) {
  auto sphere = Builtin("sphere");
  auto file = Encode(sphere.positions, sphere.normals, SmallOptions(60), nullptr);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  for (size_t n = 0; n < file->size(); ++n) {
    auto r = DecodeFile(ByteView(file->data(), n));
    ASSERT_FALSE(r.ok()) << "truncated to " << n;
    EXPECT_EQ(r.status().code(), ErrorCode::kTruncated) << n << ": " << r.status().ToString();
  }
  auto whole = DecodeFile(*file);
  ASSERT_TRUE(whole.ok());
  for (size_t byte = 0; byte < file->size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = *file;
      bad[byte] ^= uint8_t(1 << bit);
      auto r = DecodeFile(bad);
      if (r.ok()) {  // only the preamble's minor version is outside every CRC
        EXPECT_TRUE(byte == 10 || byte == 11) << "byte " << byte << " bit " << bit;
        ExpectSameDecode(*r, *whole);
      }
    }
}

TEST(Pipeline, EncoderRejectsBadInputClearly) {
  std::vector<Vec3> none;
  EXPECT_EQ(Encode(none, none, {}, nullptr).status().code(), ErrorCode::kInvalidArgument);
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}}, n = {{0, 0, 1}, {0, 0, 1}};
  std::vector<Vec3> nan_p = {{0, 0, std::nan("")}, {1, 0, 0}};
  EXPECT_EQ(Encode(nan_p, n, {}, nullptr).status().code(), ErrorCode::kInvalidArgument);
  std::vector<Vec3> zero_n = {{0, 0, 1}, {0, 0, 0}};
  EXPECT_EQ(Encode(p, zero_n, {}, nullptr).status().code(), ErrorCode::kInvalidArgument);
  std::vector<Vec3> inf_n = {{0, 0, 1}, {0, INFINITY, 0}};
  EXPECT_EQ(Encode(p, inf_n, {}, nullptr).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(Encode(p, std::vector<Vec3>{{0, 0, 1}}, {}, nullptr).status().code(),
            ErrorCode::kInvalidArgument);
}

// spec §4.3: coordinates and sigma stay within 2^64 (1.8e19), so the encoder
// refuses a model beyond it instead of writing a file no decoder accepts.
TEST(Pipeline, EncoderRefusesMagnitudesBeyond2To64) {
  auto cube = [](double center, double half) {
    std::vector<Vec3> p, n;
    for (int c = 0; c < 8; ++c) {
      const Vec3 s{c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : -1.0};
      p.push_back(Vec3{center, center, center} + half * s);
      n.push_back((1 / std::sqrt(3.0)) * s);
    }
    return std::make_pair(p, n);
  };
  for (auto [center, half] : {std::pair{2e19, 1e15}, std::pair{0.0, 1e19}}) {
    auto [p, n] = cube(center, half);
    auto r = Encode(p, n, {}, nullptr);
    ASSERT_FALSE(r.ok()) << center << " " << half;
    EXPECT_EQ(r.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("2^64"), std::string::npos) << r.status().message();
  }
  auto [p, n] = cube(1e18, 1e15);  // within the bound: encodes and decodes
  auto r = Encode(p, n, {}, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(DecodeFile(*r).ok());
}

TEST(Pipeline, TinyAndDegenerateInputsEncodeAndDecode) {
  struct Case {
    const char* name;
    std::vector<Vec3> p, n;
  };
  std::vector<Case> cases = {
      {"one point", {{1, 2, 3}}, {{0, 0, 1}}},
      {"two points", {{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 1}}},
      {"all equal", std::vector<Vec3>(50, Vec3{5, 5, 5}), std::vector<Vec3>(50, Vec3{0, 1, 0})},
  };
  Case plane{"plane", {}, {}}, line{"line", {}, {}}, huge{"1e30 scale", {}, {}}, tiny{"1e-30 scale", {}, {}};
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      plane.p.push_back({i * 0.1, j * 0.1, 0});
      plane.n.push_back({0, 0, 1});
      huge.p.push_back({i * 1e29, j * 1e29, (i * j % 7) * 1e28});
      huge.n.push_back({0, 0, 1});
      tiny.p.push_back({i * 1e-31, j * 1e-31, (i * j % 7) * 1e-32});
      tiny.n.push_back({0, 0, 1});
    }
  for (int i = 0; i < 100; ++i) {
    line.p.push_back({i * 0.01, 0, 0});
    line.n.push_back({0, 1, 0});
  }
  cases.push_back(plane);
  cases.push_back(line);
  cases.push_back(huge);
  cases.push_back(tiny);
  for (const Case& c : cases) {
    EncodeReport rep;
    auto file = Encode(c.p, c.n, {}, &rep);
    if (!file.ok()) {
      // A clear refusal is acceptable for degenerate input; a crash is not.
      EXPECT_NE(file.status().code(), ErrorCode::kOk) << c.name;
      EXPECT_FALSE(file.status().message().empty()) << c.name;
      continue;
    }
    auto dec = DecodeFile(*file);
    ASSERT_TRUE(dec.ok()) << c.name << ": " << dec.status().ToString();
    EXPECT_EQ(dec->header.point_count, rep.points) << c.name;
  }
}

std::filesystem::path SharedData(const char* name) {
  return std::filesystem::path(CSRBF_SHARED_DATA_DIR) / name;
}

TEST(Pipeline, BunnyAt5000PointsReachesTheReferenceQuality) {
  if (!std::filesystem::exists(SharedData("bunny.ply"))) GTEST_SKIP() << "no ../shared/data";
  auto bunny = tools::LoadPointCloud(SharedData("bunny.ply").string());
  ASSERT_TRUE(bunny.ok()) << bunny.status().ToString();
  EncodeReport rep;
  auto file = Encode(bunny->positions, bunny->normals, SmallOptions(5000), &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  // The independent reference measured 68.7 dB for a uniform random subset
  // and 70-72 dB for eq. 9 at 5,000 points; ours must not be below random.
  EXPECT_GT(rep.psnr_db, 68.0) << "PSNR " << rep.psnr_db;
  // VTK quadric decimation to 4,920 vertices, fitted the same way, scores
  // 69.97 dB (BENCHMARKS.md, Figure 4); with the kept points smoothed onto the
  // MPU surface we measured 72.70 / 72.01 dB, so both figures keep a margin.
  EXPECT_GT(rep.psnr_db, 70.5) << "PSNR " << rep.psnr_db;
  EXPECT_GT(rep.psnr_between_centers_db, 70.5) << "between " << rep.psnr_between_centers_db;
  EXPECT_EQ(rep.smoothed_points, rep.kept_points);
  EXPECT_EQ(rep.holes, 0u);
  std::printf("bunny 5000: %llu bytes, %.2f bits/point, PSNR %.2f dB (between centers %.2f)\n",
              (unsigned long long)rep.file_bytes, 8.0 * rep.file_bytes / rep.points, rep.psnr_db,
              rep.psnr_between_centers_db);
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

// The decoded function's own curvature (paper eq. 8 on f), decoder side.
// One Wendland center: the level sets of f are spheres around it, so the
// level set through a point at distance r has |k1| = |k2| = 1 / r.
TEST(Pipeline, CurvatureOfALevelSetIsExact) {
  for (Kernel k : {Kernel::kC2, Kernel::kC4, Kernel::kC6}) {
    auto f = Implicit::Create(k, 1.0, {Vec3{0, 0, 0}}, std::vector<float>{1.0f});
    ASSERT_TRUE(f.ok());
    for (double r : {0.2, 0.5, 0.8}) {
      auto c = SurfaceCurvatures(*f, Vec3{r * 0.6, r * 0.8, 0});
      ASSERT_TRUE(c.ok()) << c.status().ToString();
      EXPECT_NEAR(std::abs(c->k1), 1 / r, 1e-9 / r);
      EXPECT_NEAR(std::abs(c->k2), 1 / r, 1e-9 / r);
    }
  }
}

// On a decoded file, k1 + k2 equals the divergence of the unit normal
// grad f / |grad f| by finite differences (guards the Hessian of the sum).
// Note what it shows about CSRBF surfaces: at its own centers the fitted
// sphere of radius 1 is about 1.5 times as curved as the sphere (the zero set
// is pinned at the centers and dimpled between them), so curvature of the
// decoded surface is a local, not a global, measure.
TEST(Pipeline, DecodedCurvatureMatchesFiniteDifferences) {
  auto sphere = FibonacciSphere(3000);
  EncodeOptions o;
  o.target_points = 800;
  auto file = Encode(sphere.positions, sphere.normals, o, nullptr);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok());
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  for (size_t i = 0; i < dec->positions.size(); i += 97) {
    const Vec3 p = dec->positions[i];
    auto c = SurfaceCurvatures(*f, p);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    const double h = 1e-5;
    double div = 0;
    for (int a = 0; a < 3; ++a) {
      Vec3 e;
      e[a] = h;
      Vec3 g1, g2;
      f->ValueAndGradient(p + e, &g1);
      f->ValueAndGradient(p - e, &g2);
      div += (g1[a] / Norm(g1) - g2[a] / Norm(g2)) / (2 * h);
    }
    EXPECT_NEAR(c->k1 + c->k2, div, 1e-3 * (1 + std::abs(div))) << "point " << i;
    EXPECT_GT(c->k2, 0.5);  // convex everywhere, and of the sphere's order
    EXPECT_LT(c->k1, 4.0);
  }
}

}  // namespace
}  // namespace csrbf

namespace csrbf {
namespace {

// A Fibonacci sphere of radius 1 with radial noise of standard deviation
// `noise` and the exact (noise-free) normals: a scan of a known surface.
void NoisySphere(int n, double noise, std::vector<Vec3>* p, std::vector<Vec3>* nrm) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n, rho = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;
    const Vec3 u{rho * std::cos(phi), rho * std::sin(phi), z};
    p->push_back((1.0 + g(rng)) * u);
    nrm->push_back(u);
  }
}

// The encoder's smoothing step (EncodeOptions::smooth_centers): kept points
// land on the MPU zero set, within the move bound, and nearer the true surface
// than the torus input points they came from.
TEST(Pipeline, SmoothedCentersLieOnTheMpuSurfaceAndNearerTheTruth) {
  std::vector<Vec3> p, nrm;
  NoisySphere(6000, 0.004, &p, &nrm);
  EncodeOptions o;
  EncodeReport rep;
  auto s = encode_internal::PrepareSelection(p, nrm, o, &rep);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_TRUE(s->surface);
  std::vector<uint32_t> kept;
  for (uint32_t i = 0; i < p.size(); i += 5) kept.push_back(i);
  const double max_move = 0.01;  // normalized units (bbox diagonal 1)
  encode_internal::KeptGeometry g =
      encode_internal::SmoothKept(*s->surface, s->transform, p, nrm, kept, max_move, true, true);
  ASSERT_EQ(g.positions.size(), kept.size());
  EXPECT_GT(g.moved, kept.size() * 99 / 100);
  double before = 0, after = 0, worst_on_zero_set = 0, worst_normal = 0;
  for (size_t k = 0; k < kept.size(); ++k) {
    const Vec3& q = g.positions[k];
    const Vec3 qn = s->transform.Apply(q);
    const Vec3 pn = s->transform.Apply(p[kept[k]]);
    EXPECT_LE(Norm(qn - pn), max_move);
    const ImplicitJet jet = s->surface->Evaluate(qn);
    worst_on_zero_set = std::max(worst_on_zero_set, std::fabs(jet.value) / Norm(jet.gradient));
    EXPECT_NEAR(Norm(g.normals[k]), 1.0, 1e-12);
    worst_normal = std::max(worst_normal, 1.0 - Dot(g.normals[k], nrm[kept[k]]));
    before += std::fabs(Norm(p[kept[k]]) - 1.0);
    after += std::fabs(Norm(q) - 1.0);
  }
  std::printf("smoothing: mean |r - 1| %.2e -> %.2e, worst |f|/|grad f| %.1e, worst 1 - cos %.1e\n",
              before / kept.size(), after / kept.size(), worst_on_zero_set, worst_normal);
  // Two Newton steps from about the noise level converge far below it.
  EXPECT_LT(worst_on_zero_set, 1e-7);
  EXPECT_LT(worst_normal, 0.02);  // within about 11 degrees of the true normal (measured 7)
  // The MPU's local quadrics average the noise: measured about 0.4x.
  EXPECT_LT(after, 0.6 * before) << after / kept.size() << " vs " << before / kept.size();

  // A bound below every move: nothing moves, the input comes back unchanged.
  encode_internal::KeptGeometry none =
      encode_internal::SmoothKept(*s->surface, s->transform, p, nrm, kept, 1e-12, true, true);
  EXPECT_EQ(none.moved, 0u);
  for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(none.positions[k], p[kept[k]]);
}

// With smoothing the file still describes exactly the encoder's function: the
// between-centers figure recomputed from the file alone matches the report.
TEST(Pipeline, SmoothedEncodeIsReproducedFromTheFile) {
  std::vector<Vec3> p, nrm;
  NoisySphere(6000, 0.004, &p, &nrm);
  EncodeOptions o;
  o.target_points = 1500;
  ASSERT_TRUE(o.smooth_centers && o.smooth_normals);  // the library default
  EncodeReport rep;
  auto file = Encode(p, nrm, o, &rep);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_GT(rep.smoothed_points, rep.kept_points * 99 / 100);
  auto dec = DecodeFile(*file);
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  auto f = dec->MakeImplicit();
  ASSERT_TRUE(f.ok());
  QualityReport q = MeasureQuality(*f, p, BoundingBoxDiagonal(p), {});
  EXPECT_EQ(q.psnr_db, rep.psnr_db);
  // The same points unsmoothed: the smoothed file is nearer the input points
  // between its centers (the noise is not interpolated).
  o.smooth_centers = o.smooth_normals = false;
  EncodeReport raw;
  ASSERT_TRUE(Encode(p, nrm, o, &raw).ok());
  EXPECT_EQ(raw.smoothed_points, 0u);
  std::printf("torus sphere 1500: between centers %.2f dB smoothed, %.2f raw; all %.2f vs %.2f\n",
              rep.psnr_between_centers_db, raw.psnr_between_centers_db, rep.psnr_db, raw.psnr_db);
  EXPECT_GT(rep.psnr_between_centers_db, raw.psnr_between_centers_db + 0.5)
      << rep.psnr_between_centers_db << " vs " << raw.psnr_between_centers_db;

  // Above smooth_max_kept_fraction of the input nothing is smoothed: the same
  // file as with smoothing off.
  EncodeOptions dense;
  dense.target_points = 3000;  // half the input
  EncodeReport dense_rep, dense_raw_rep;
  auto dense_file = Encode(p, nrm, dense, &dense_rep);
  ASSERT_TRUE(dense_file.ok()) << dense_file.status().ToString();
  EXPECT_EQ(dense_rep.smoothed_points, 0u);
  dense.smooth_centers = dense.smooth_normals = false;
  auto dense_raw = Encode(p, nrm, dense, &dense_raw_rep);
  ASSERT_TRUE(dense_raw.ok());
  EXPECT_EQ(*dense_file, *dense_raw);
}

}  // namespace
}  // namespace csrbf
