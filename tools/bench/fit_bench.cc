// Throughput of the fit core on the shared bunny: PLY read, CSRBF solve with
// each solver, and evaluation of f and grad f. Skips (reports an error) when
// ../shared/data is absent.
//
//   fit_bench --benchmark_filter=Solve
//
// BM_Solve/<points>/<solver>/<threads>: bunny, <points> uniform random points
// (2x centers); BM_SolveIgea: igea.ply, for the 200,000-center size the
// bunny cannot reach. The CPU column is the process's (all threads): compare
// thread counts by wall time on a quiet machine, solvers by CPU time.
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

const std::string kIgea = std::string(CSRBF_SHARED_DATA_DIR) + "/igea.ply";

const PointCloud* Load(const std::string& path) {
  auto r = ReadPlyFile(path);
  return r.ok() ? new PointCloud(std::move(r).value()) : nullptr;
}

const PointCloud* Bunny() {
  static const PointCloud* cloud = Load(kBunny);
  return cloud;
}

const PointCloud* Igea() {
  static const PointCloud* cloud = Load(kIgea);
  return cloud;
}

// Uniform random subset with the reference choices of the fit issue.
struct Problem {
  std::vector<Vec3> centers;
  std::vector<double> targets;
  double sigma = 0;
};

Problem MakeProblem(size_t n, const PointCloud& c) {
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

void RunSolve(benchmark::State& state, const PointCloud* cloud) {
  if (!cloud) {
    state.SkipWithError("model absent");
    return;
  }
  const Problem pr = MakeProblem(static_cast<size_t>(state.range(0)), *cloud);
  FitOptions opt;
  opt.sigma = pr.sigma;
  opt.solver = static_cast<SolverKind>(state.range(1));
  opt.threads = static_cast<int>(state.range(2));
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
  state.counters["residual"] = rep.relative_residual;
  state.counters["ic_shift"] = rep.ic_shift;
  state.SetLabel(rep.solver);
}

void BM_Solve(benchmark::State& state) { RunSolve(state, Bunny()); }
BENCHMARK(BM_Solve)
    ->ArgsProduct({{2000, 5000, 10000, 20000}, {1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);

void BM_SolveIgea(benchmark::State& state) { RunSolve(state, Igea()); }
BENCHMARK(BM_SolveIgea)
    ->ArgsProduct({{100000}, {2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);

void BM_EvaluateGradient(benchmark::State& state) {
  if (!Bunny()) {
    state.SkipWithError("bunny.ply absent");
    return;
  }
  const Problem pr = MakeProblem(5000, *Bunny());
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
