// The least-squares fit (SolveCsrbfLeastSquares, EncodeOptions::fit) must
// not invent surface: its exact reverse error (samples of the decoded
// surface to the input, exact_error.h) stays within 0.5 dB of the
// interpolating fit's while its forward error improves. On igea at 2,000
// points the former center weight 1 grew sheets there (reverse PSNR ~10 dB
// below the interpolation's, BENCHMARKS.md "Least-squares coefficients");
// the default weight does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/encoder.h"
#include "csrbf/exact_error.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"
#include "tests/fit_core/shapes.h"

namespace csrbf {
namespace {

// A torus whose 240 centers carry normals tilted by 0.2 rad (as coarse
// normal coding does), fitted to 10,240 points of the true torus.
TEST(LeastSquaresSurface, TorusGainsForwardAndKeepsItsReverseError) {
  const testing::Oriented data = testing::Torus(160, 64, 1.0, 0.4, 8);
  testing::Oriented kept = testing::Torus(24, 10, 1.0, 0.4, 7);
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0, 1);
  for (Vec3& n : kept.normals) {
    Vec3 r{gauss(rng), gauss(rng), gauss(rng)};
    r = r - Dot(r, n) * n;
    n = std::cos(0.2) * n + (std::sin(0.2) / Norm(r)) * r;
  }
  FitOptions fit;
  fit.kernel = Kernel::kC2;
  fit.sigma = 3.0 * MeanKthNeighborDistance(kept.positions, 10);
  const double delta = DefaultDelta(kept.positions, fit.sigma);
  const std::vector<Vec3> centers = BuildCenters(kept.positions, kept.normals, delta).value();
  const std::vector<double> targets = BuildTargets(kept.positions.size(), delta).value();
  const std::vector<double> interpolated = SolveCsrbf(centers, targets, fit, nullptr).value();
  auto least_squares = SolveCsrbfLeastSquares(centers, targets, data.positions, fit,
                                              LeastSquaresOptions(), interpolated, nullptr);
  ASSERT_TRUE(least_squares.ok()) << least_squares.status().ToString();
  auto measure = [&](const std::vector<double>& lambda) {
    const Implicit f = Implicit::Create(fit.kernel, fit.sigma, centers, lambda).value();
    ExactErrorOptions o;
    o.mesh_resolution = 128;
    o.reverse_samples = 20000;
    auto r = MeasureExactError(f, kept.positions, ReferenceSurface{data.positions, data.normals, {}}, o);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? *r : ExactErrorReport{};
  };
  const ExactErrorReport before = measure(interpolated), after = measure(*least_squares);
  // Measured: forward 75.0 -> 80.2 dB, reverse 68.7 -> 70.1 dB.
  EXPECT_GT(after.forward.rms_psnr_db, before.forward.rms_psnr_db + 3.0);
  EXPECT_GT(after.reverse.rms_psnr_db, before.reverse.rms_psnr_db - 0.5);
  EXPECT_LT(after.hausdorff, 1.5 * before.hausdorff);
}

struct Figures {
  uint64_t bytes = 0;
  double forward = 0, reverse = 0;  // exact RMS PSNR, dB
};

class IgeaAtTwoThousandPoints : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string path = std::string(CSRBF_SHARED_DATA_DIR) + "/igea.ply";
    if (!std::filesystem::exists(path)) return;
    PlyReadOptions po;
    po.keep_triangles = true;
    auto read = ReadPlyFile(path, po);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    cloud_ = new PointCloud(std::move(*read));
  }
  static void TearDownTestSuite() {
    delete cloud_;
    cloud_ = nullptr;
  }
  void SetUp() override {
    if (!cloud_) GTEST_SKIP() << "needs ../shared/data/igea.ply";
  }
  // center_weight 0: the interpolating fit with the former default coding
  // (8 normal bits, B = 16).
  static Figures Encoded(double center_weight) {
    EncodeOptions eo;
    eo.fit = FitMethod::kInterpolate;
    eo.normal_bits = 8;
    eo.coefficients = {CoefficientMode::kLossyAdaptive, 16, 0};
    eo.target_points = 2000;
    eo.measure_exact_error = true;
    eo.input_triangles = cloud_->triangles;
    eo.exact_error.threads = 2;
    if (center_weight > 0) {
      eo.fit = FitMethod::kLeastSquares;
      eo.least_squares.center_weight = center_weight;
      eo.coefficients = {CoefficientMode::kLossyAdaptive, 14, 0};
      eo.normal_bits = 4;
    }
    EncodeReport rep;
    auto file = Encode(cloud_->positions, cloud_->normals, eo, &rep);
    EXPECT_TRUE(file.ok()) << file.status().ToString();
    EXPECT_TRUE(rep.exact_measured) << rep.exact_error_status;
    if (!file.ok() || !rep.exact_measured) return {};
    return {file->size(), rep.exact.forward.rms_psnr_db, rep.exact.reverse.rms_psnr_db};
  }
  static PointCloud* cloud_;
};

PointCloud* IgeaAtTwoThousandPoints::cloud_ = nullptr;

TEST_F(IgeaAtTwoThousandPoints, TheDefaultWeightInventsNoSurfaceWhereWeightOneDid) {
  const Figures interpolated = Encoded(0);
  const Figures weight_one = Encoded(1.0);
  const Figures least_squares = Encoded(LeastSquaresOptions().center_weight);
  for (const Figures* f : {&interpolated, &weight_one, &least_squares})
    std::printf("igea 2k: %llu B, exact forward %.2f dB, reverse %.2f dB\n",
                static_cast<unsigned long long>(f->bytes), f->forward, f->reverse);
  // Measured (resolution 256, 100,000 samples): interpolation 16,100 B,
  // 61.09 / 61.32 dB forward / reverse; weight 1 12,848 B, 64.53 / 51.40;
  // the default 13,185 B, 63.86 / 64.36.
  EXPECT_LT(weight_one.reverse, interpolated.reverse - 5.0);
  EXPECT_GT(least_squares.reverse, interpolated.reverse - 0.5);
  EXPECT_GT(least_squares.forward, interpolated.forward + 2.0);
  EXPECT_LT(least_squares.bytes, interpolated.bytes * 9 / 10);
}

}  // namespace
}  // namespace csrbf
