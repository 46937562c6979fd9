// Reference figures of the issue: bunny, uniform random subsample, Wendland
// C2, sigma = 2 x mean distance to the 10th nearest neighbour of the subset,
// delta = half the mean nearest-neighbour distance, outward off-surface
// points, LDL^T (here kAuto). An independent implementation measured 61.6 / 68.7 / 74.7 dB
// (paper's metric) at 2,000 / 5,000 / 10,000 points.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"
#include "csrbf/psnr.h"
#include "tests/fit_core/shuffled_bunny.h"

namespace csrbf {
namespace {

struct Case {
  size_t n;
  double reference_db;
};

TEST(BunnyPsnrTest, UniformRandomSubsampleMatchesReference) {
  std::string error;
  const auto bunny = testing::LoadShuffledBunny(&error);
  ASSERT_TRUE(error.empty()) << error;
  if (!bunny) GTEST_SKIP() << "bunny.ply absent";
  const PointCloud* cloud = &bunny->cloud;
  const std::vector<Vec3>& all = cloud->positions;
  const double peak = bunny->peak;
  const std::vector<uint32_t>& perm = bunny->perm;

  for (const Case c : {Case{2000, 61.6}, Case{5000, 68.7}, Case{10000, 74.7}}) {
    std::vector<uint32_t> pick(perm.begin(), perm.begin() + c.n);
    std::sort(pick.begin(), pick.end());
    std::vector<Vec3> p, n;
    std::vector<uint8_t> is_center(all.size(), 0);
    for (uint32_t i : pick) {
      p.push_back(all[i]);
      n.push_back(cloud->normals[i]);
      is_center[i] = 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double sigma = 2.0 * MeanKthNeighborDistance(p, 10);
    const double delta = 0.5 * MeanNearestNeighborDistance(p);
    auto centers = BuildCenters(p, n, delta);
    auto targets = BuildTargets(p.size(), delta);
    ASSERT_TRUE(centers.ok() && targets.ok());
    FitOptions opt;
    opt.kernel = Kernel::kC2;
    opt.sigma = sigma;
    // kAuto: LDL^T at 2,000 points, CG + IC above (the reference used LDL^T;
    // the PSNR of both agrees to 0.01 dB: fit_bench, SolvePcgTest).
    opt.solver = SolverKind::kAuto;
    FitReport rep;
    auto lambda = SolveCsrbf(*centers, *targets, opt, &rep);
    ASSERT_TRUE(lambda.ok()) << lambda.status().ToString();
    auto f = Implicit::Create(Kernel::kC2, sigma, *centers, *lambda);
    ASSERT_TRUE(f.ok());
    const QualityReport q = MeasureQuality(*f, all, peak, is_center);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "bunny N=%zu: psnr %.2f dB (ref %.1f), between centers %.2f dB, with penalty %.2f dB, "
        "holes %zu, zero-grad %zu, nnz %zu, residual %.2g, solve %.3f s, total %.3f s\n",
        c.n, q.psnr_db, c.reference_db, q.psnr_between_centers_db, q.psnr_with_penalty_db,
        q.holes, q.skipped_zero_gradient, rep.nnz, rep.relative_residual, rep.seconds, secs);
    EXPECT_NEAR(q.psnr_db, c.reference_db, 0.6) << "N=" << c.n;
    EXPECT_LT(q.psnr_between_centers_db, q.psnr_db);
  }
}

}  // namespace
}  // namespace csrbf
