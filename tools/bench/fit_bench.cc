// Throughput of the fit core on the shared bunny: PLY read, CSRBF solve with
// each solver, and evaluation of f and grad f. Skips (reports an error) when
// ../shared/data is absent.
//
//   fit_bench --benchmark_filter=Solve --benchmark_min_time=0.1
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/implicit.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"

namespace csrbf {
namespace {

const std::string kBunny = std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply";

const PointCloud* Bunny() {
  static const PointCloud* cloud = [] {
    auto r = ReadPlyFile(kBunny);
    return r.ok() ? new PointCloud(std::move(r).value()) : nullptr;
  }();
  return cloud;
}

// Uniform random subset with the reference choices of the fit issue.
struct Problem {
  std::vector<Vec3> centers;
  std::vector<double> targets;
  double sigma = 0;
};

Problem MakeProblem(size_t n) {
  const PointCloud& c = *Bunny();
  std::vector<uint32_t> perm(c.positions.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::mt19937 rng(2006);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Vec3> p, nn;
  for (size_t k = 0; k < std::min(n, perm.size()); ++k) {
    p.push_back(c.positions[perm[k]]);
    nn.push_back(c.normals[perm[k]]);
  }
  Problem pr;
  pr.sigma = 2.0 * MeanKthNeighborDistance(p, 10);
  const double delta = 0.5 * MeanNearestNeighborDistance(p);
  pr.centers = BuildCenters(p, nn, delta).value();
  pr.targets = BuildTargets(p.size(), delta).value();
  return pr;
}

void BM_ReadBunny(benchmark::State& state) {
  for (auto _ : state) {
    auto r = ReadPlyFile(kBunny);
    if (!r.ok()) {
      state.SkipWithError("bunny.ply absent");
      return;
    }
    benchmark::DoNotOptimize(r->positions.data());
  }
}
BENCHMARK(BM_ReadBunny)->Unit(benchmark::kMillisecond);

void BM_Solve(benchmark::State& state) {
  if (!Bunny()) {
    state.SkipWithError("bunny.ply absent");
    return;
  }
  const Problem pr = MakeProblem(static_cast<size_t>(state.range(0)));
  FitOptions opt;
  opt.sigma = pr.sigma;
  opt.solver = static_cast<SolverKind>(state.range(1));
  FitReport rep;
  for (auto _ : state) {
    auto l = SolveCsrbf(pr.centers, pr.targets, opt, &rep);
    if (!l.ok()) {
      state.SkipWithError(l.status().ToString().c_str());
      return;
    }
  }
  state.counters["centers"] = static_cast<double>(pr.centers.size());
  state.counters["nnz"] = static_cast<double>(rep.nnz);
  state.counters["iterations"] = rep.iterations;
  state.counters["assembly_s"] = rep.assembly_seconds;
  state.counters["factor_s"] = rep.factor_seconds;
  state.SetLabel(rep.solver);
}
BENCHMARK(BM_Solve)
    ->ArgsProduct({{2000, 5000, 10000, 20000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_EvaluateGradient(benchmark::State& state) {
  if (!Bunny()) {
    state.SkipWithError("bunny.ply absent");
    return;
  }
  const Problem pr = MakeProblem(5000);
  FitOptions opt;
  opt.sigma = pr.sigma;
  auto l = SolveCsrbf(pr.centers, pr.targets, opt, nullptr);
  auto f = Implicit::Create(Kernel::kC2, pr.sigma, pr.centers, l.value());
  const std::vector<Vec3>& q = Bunny()->positions;
  std::vector<double> v(q.size());
  std::vector<Vec3> g(q.size());
  for (auto _ : state) {
    (void)f->EvaluateMany(q, v, g, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(q.size()));
}
BENCHMARK(BM_EvaluateGradient)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csrbf

BENCHMARK_MAIN();
