// Manual solver comparison on the bunny (not part of the default run: the
// tests are DISABLED_; run with --gtest_also_run_disabled_tests
// --gtest_filter='*SolverSpeed*'). Figures are quoted in the fit report.
// Environment: CSRBF_SPEED_SIZES=<points>, CSRBF_SPEED_TOL=<tolerance>,
// CSRBF_SPEED_NO_LDLT / _NO_JACOBI / _NO_EVAL=1 to skip those parts (the
// tolerance sweep behind FitOptions::tolerance used all three).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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

namespace csrbf {
namespace {

TEST(SolverSpeedTest, DISABLED_BunnySolvers) {
  const std::string path = std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  auto cloud = ReadPlyFile(path);
  ASSERT_TRUE(cloud.ok());
  const std::vector<Vec3>& all = cloud->positions;
  const double peak = BoundingBoxDiagonal(all);
  std::vector<uint32_t> perm(all.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::mt19937 rng(2006);
  std::shuffle(perm.begin(), perm.end(), rng);
  const char* sizes_env = std::getenv("CSRBF_SPEED_SIZES");
  std::vector<size_t> sizes = {5000, 10000, 20000};
  if (sizes_env) sizes = {static_cast<size_t>(std::atoi(sizes_env))};
  for (size_t n : sizes) {
    std::vector<Vec3> p, nn;
    for (size_t k = 0; k < n; ++k) {
      p.push_back(all[perm[k]]);
      nn.push_back(cloud->normals[perm[k]]);
    }
    const double sigma = 2.0 * MeanKthNeighborDistance(p, 10);
    const double delta = 0.5 * MeanNearestNeighborDistance(p);
    auto centers = BuildCenters(p, nn, delta).value();
    auto targets = BuildTargets(p.size(), delta).value();
    const char* tol_env = std::getenv("CSRBF_SPEED_TOL");
    const char* skip_ldlt = std::getenv("CSRBF_SPEED_NO_LDLT");
    for (SolverKind kind : {SolverKind::kLdlt, SolverKind::kCgIncompleteCholesky,
                            SolverKind::kCgJacobi}) {
      if (kind == SolverKind::kLdlt && skip_ldlt) continue;
      if (kind == SolverKind::kCgJacobi && std::getenv("CSRBF_SPEED_NO_JACOBI")) continue;
      FitOptions opt;
      opt.sigma = sigma;
      opt.solver = kind;
      opt.tolerance = tol_env ? std::atof(tol_env) : 1e-10;
      FitReport rep;
      auto lambda = SolveCsrbf(centers, targets, opt, &rep);
      if (!lambda.ok()) {
        std::printf("N=%zu %d: %s\n", n, int(kind), lambda.status().ToString().c_str());
        continue;
      }
      std::vector<float> l32(lambda->begin(), lambda->end());
      auto f = Implicit::Create(Kernel::kC2, sigma, centers, l32).value();
      const QualityReport q = MeasureQuality(f, all, peak, {}, 2);
      if (kind == SolverKind::kCgIncompleteCholesky && !std::getenv("CSRBF_SPEED_NO_EVAL")) {
        // Evaluation throughput: f and grad f at ~1M points near the surface.
        std::vector<Vec3> queries;
        for (int rep = 0; rep < 28; ++rep) {
          for (const Vec3& x : all) queries.push_back(x + Vec3{1e-4 * rep, 0, 0});
        }
        std::vector<double> v(queries.size());
        std::vector<Vec3> g(queries.size());
        const auto te = std::chrono::steady_clock::now();
        ASSERT_TRUE(f.EvaluateMany(queries, v, g, 1).ok());
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
        std::printf("N=%zu evaluate f+grad at %zu points, 1 thread: %.3f s (%.2f M/s)\n", n,
                    queries.size(), secs, queries.size() / secs * 1e-6);
      }
      std::printf(
          "N=%zu centers=%zu %-9s nnz=%zu it=%d resid=%.2g assembly=%.3fs total=%.3fs "
          "psnr(float32)=%.2f\n",
          n, centers.size(), rep.solver.c_str(), rep.nnz, rep.iterations, rep.relative_residual,
          rep.assembly_seconds, rep.seconds, q.psnr_db);
    }
  }
}

}  // namespace
}  // namespace csrbf
