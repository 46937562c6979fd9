// Throughput of MPU curvature and the prioritized subsampler on the bunny,
// the generated adaptive blob (tools/common/adaptive_blob.h) and
// builtin:adaptive (tools/common/builtin_shapes.h), plus
// measurement modes outside Google Benchmark:
//
//   subsample_bench                  Google Benchmark cases (BM_*)
//   subsample_bench --psnr-table     PSNR at 2k/5k/10k points: uniform random vs
//                                    eq. 9 at several epsilon and alpha
//                                    (env EPS_LIST, ALPHA_LIST: comma lists;
//                                    eps -1 = the paper's 1/m, alpha 0 = auto)
//   subsample_bench --two-level-table  bunny PSNR, one level vs two levels
//                                    at the encoder's settings (auto alpha)
//   subsample_bench --curvature-stats  MPU build/evaluate split on the bunny
//                                    (env MPU_MAX_ERROR, MPU_MAX_FIT)
//   subsample_bench --rate-table     removals per CPU second of the encoder's
//                                    subsampling path (both density
//                                    exponents) at 2k/5k/10k, every shared
//                                    model, the blob and builtin:adaptive
//                                    (env MODELS, REPS)
//   subsample_bench --density-table  ours (env EXPONENTS: density_exponent
//                                    list) against random subsets, exact
//                                    forward and Taubin PSNR, bytes, on every
//                                    shared model and the blob (env MODELS)
//   subsample_bench --encode-table   Encode with the defaults at the corpus
//                                    sizes on every shared model, the blob
//                                    and every generated shape: exact
//                                    forward and paper PSNR, file hash
//                                    (env MODELS)
//   subsample_bench --order-hash     a 64-bit FNV-1a of the removal order and
//                                    the cost bits on the bunny at several
//                                    settings: equal before and after a
//                                    speed change means the same run
//
// One size of the scaling run alone (the encoder on N generated torus points
// to COUNT: 1%, 10%, a point count or default; prints the scaling section's
// raw line of stage times, see tools/bench/scaling.cc; peak RSS with
// /usr/bin/time -v):
//   csrbf-bench --scaling-child N COUNT
//
// The fit follows the reference figures: Wendland C2, sigma = 2 x mean
// distance to the 10th nearest neighbour of the subset (beta = 1.5 with
// support_size.h's rule), delta = DefaultDelta, LDL^T below 60k centers.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "codec/encode/pipeline.h"
#include "csrbf/csrbf_fit.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/point_queries.h"
#include "csrbf/exact_error.h"
#include "csrbf/curvature.h"
#include "csrbf/implicit.h"
#include "csrbf/normalize.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"
#include "csrbf/psnr.h"
#include "csrbf/subsample.h"
#include "csrbf/support_size.h"
#include "tools/common/adaptive_blob.h"
#include "tools/common/builtin_shapes.h"

namespace csrbf {
namespace {

struct Model {
  std::vector<Vec3> points, normals;
  std::vector<double> kmax;
  bool ok = false;
};

// The points with their MPU curvatures (ok = false when that failed).
Model WithCurvatures(std::vector<Vec3> points, std::vector<Vec3> normals) {
  Model b;
  b.points = std::move(points);
  b.normals = std::move(normals);
  auto k = EstimateCurvatures(b.points, b.normals, MpuOptions{});
  if (!k.ok()) {
    std::fprintf(stderr, "curvature: %s\n", k.status().ToString().c_str());
    return b;
  }
  b.kmax = MaxAbsCurvatures(*k);
  b.ok = true;
  return b;
}

const Model& Bunny() {
  static Model m = [] {
    auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
    if (!cloud.ok()) {
      std::fprintf(stderr, "bunny: %s\n", cloud.status().ToString().c_str());
      return Model{};
    }
    return WithCurvatures(std::move(cloud->positions), std::move(cloud->normals));
  }();
  return m;
}

// The generated adaptively sampled blob (tools/common/adaptive_blob.h) at
// about 62,000 points, the size of the adaptive model of issue 15.
const Model& Adaptive() {
  static Model m = [] {
    shapes::AdaptiveBlob blob = shapes::MakeAdaptiveBlob(62000);
    return WithCurvatures(std::move(blob.positions), std::move(blob.normals));
  }();
  return m;
}

// The corpus's adaptively sampled generated shape (builtin:adaptive, the
// peanut of tools/common/builtin_shapes.h, ~40,000 points, density varying
// 100:1): issue 15 item 5's "adaptively sampled generated shape".
const Model& Peanut() {
  static Model m = [] {
    auto c = tools::GenerateShape("adaptive");
    if (!c.ok()) {
      std::fprintf(stderr, "builtin:adaptive: %s\n", c.status().ToString().c_str());
      return Model{};
    }
    return WithCurvatures(std::move(c->positions), std::move(c->normals));
  }();
  return m;
}

// 64-bit FNV-1a over the low `bytes` bytes of each value added, low byte
// first: the fingerprints of runs and files that the tables print.
struct Fnv1a {
  uint64_t h = 1469598103934665603ull;
  void Add(uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) {
      h ^= (v >> (8 * b)) & 0xff;
      h *= 1099511628211ull;
    }
  }
};

// The tables' exact measurement: forward only is reported, so a coarser
// mesh (its only use there is the global fallback search, each point still
// ends on f = 0 by projection), few reverse samples, at most 30,000 points.
ExactErrorOptions TableExactOptions() {
  ExactErrorOptions eo;
  eo.mesh_resolution = 128;
  eo.reverse_samples = 1000;
  eo.max_forward_points = 30000;
  return eo;
}

// A comma-separated list of numbers ("1,2.5,1e6").
std::vector<double> ParseList(const char* s) {
  std::vector<double> out;
  for (const char* p = s; *p;) {
    char* end;
    out.push_back(std::strtod(p, &end));
    p = *end ? end + 1 : end;
  }
  return out;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct FitScore {
  double psnr = NAN, psnr_between = NAN, seconds = 0;
  size_t holes = 0;
};

// Fits the CSRBF on `subset` of `m` (beta = 1.5) and scores it on all points.
FitScore FitAndScore(const Model& m, const std::vector<uint32_t>& subset_in) {
  FitScore score;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> pos, nor;
  for (uint32_t i : subset_in) pos.push_back(m.points[i]);
  // Coincident centers make Phi singular: keep the first of each position.
  std::vector<uint32_t> subset;
  for (uint32_t u : UniquePointIndices(pos)) subset.push_back(subset_in[u]);
  pos.clear();
  for (uint32_t i : subset) {
    pos.push_back(m.points[i]);
    nor.push_back(m.normals[i]);
  }
  auto rec = RecommendedSupportSize(pos);
  if (!rec.ok()) return score;
  const double sigma = 1.5 * *rec;
  const double delta = DefaultDelta(pos, sigma);
  auto centers = BuildCenters(pos, nor, delta);
  auto targets = BuildTargets(pos.size(), delta);
  if (!centers.ok() || !targets.ok()) return score;
  FitOptions fo;
  fo.sigma = sigma;
  auto lambda = SolveCsrbf(*centers, *targets, fo, nullptr);
  if (!lambda.ok()) {
    std::fprintf(stderr, "fit: %s\n", lambda.status().ToString().c_str());
    return score;
  }
  auto f = Implicit::Create(Kernel::kC2, sigma, *centers, *lambda);
  if (!f.ok()) return score;
  score.seconds = Seconds(t0);
  std::vector<uint8_t> is_center(m.points.size(), 0);
  for (uint32_t i : subset) is_center[i] = 1;
  const QualityReport q =
      MeasureQuality(*f, m.points, BoundingBoxDiagonal(m.points), is_center, 1);
  score.psnr = q.psnr_db;
  score.psnr_between = q.psnr_between_centers_db;
  score.holes = q.holes;
  return score;
}

// The kept set at `target` from a run to a smaller target (nesting).
std::vector<uint32_t> KeptAt(const SubsampleResult& r, size_t target) {
  std::vector<uint32_t> kept = r.kept;
  for (size_t t = r.removal_order.size(); t-- > 0 && kept.size() < target;) {
    kept.push_back(r.removal_order[t]);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

int PsnrTable() {
  const Model& m = Bunny();
  if (!m.ok) return 1;
  std::vector<double> sorted = m.kmax;
  std::sort(sorted.begin(), sorted.end());
  std::printf("bunny: %zu points, bbox diagonal %.4f, median max|k| %.2f, p90 %.2f, p99 %.2f\n",
              m.points.size(), BoundingBoxDiagonal(m.points), sorted[sorted.size() / 2],
              sorted[sorted.size() * 9 / 10], sorted[sorted.size() * 99 / 100]);
  const size_t targets[3] = {2000, 5000, 10000};
  std::printf("%-22s %5s %6s | %-14s %-14s %-14s  (psnr / between-centers dB)\n", "method",
              "alpha", "minden", "2000", "5000", "10000");
  {
    std::mt19937_64 rng(1);
    std::vector<uint32_t> perm(m.points.size());
    for (uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::printf("%-22s %5s %6s |", "uniform random", "-", "-");
    for (size_t t : targets) {
      std::vector<uint32_t> s(perm.begin(), perm.begin() + static_cast<std::ptrdiff_t>(t));
      std::sort(s.begin(), s.end());
      const FitScore f = FitAndScore(m, s);
      std::printf(" %6.2f/%6.2f", f.psnr, f.psnr_between);
    }
    std::printf("\n");
  }
  const char* eps_env = std::getenv("EPS_LIST");
  const char* alpha_env = std::getenv("ALPHA_LIST");
  std::vector<double> eps_list = {-1, 0.1, 0.3, 1, 3, 10, 1e6};  // -1: the paper's 1/m
  std::vector<double> alpha_list = {1.0, 1.5, 2.0, 2.5};
  if (eps_env) eps_list = ParseList(eps_env);
  if (alpha_env) alpha_list = ParseList(alpha_env);
  for (double eps : eps_list) {
    for (double alpha : alpha_list) {
      SubsampleOptions o;
      o.alpha = alpha;
      if (eps < 0) {
        o.epsilon_absolute = 1.0;
      } else {
        o.epsilon_relative = eps;
      }
      o.target_points = 2000;
      o.min_density = false;
      const auto t0 = std::chrono::steady_clock::now();
      auto r = Subsample(m.points, m.kmax, o);
      const double sec = Seconds(t0);
      if (!r.ok()) return 1;
      // Where the paper's rule (min_density) would have stopped.
      size_t minden = 0;
      {
        SubsampleOptions om = o;
        om.min_density = true;
        om.target_points = 0;
        auto rm = Subsample(m.points, m.kmax, om);
        if (rm.ok()) minden = rm->kept.size();
      }
      char name[64];
      if (eps < 0) {
        std::snprintf(name, sizeof(name), "eq9 eps=1/m (paper)");
      } else {
        std::snprintf(name, sizeof(name), "eq9 eps_rel=%g", eps);
      }
      std::printf("%-22s %5.2f %6zu |", name, alpha, minden);
      std::string chosen;
      for (size_t t : targets) {
        if (alpha == 0) {
          // Automatic alpha depends on the target: one run per target.
          SubsampleOptions ot = o;
          ot.target_points = static_cast<uint32_t>(t);
          auto rt = Subsample(m.points, m.kmax, ot);
          if (!rt.ok()) return 1;
          char buf[16];
          std::snprintf(buf, sizeof(buf), " %.2f", rt->alpha);
          chosen.append(buf);
          const FitScore f = FitAndScore(m, rt->kept);
          std::printf(" %6.2f/%6.2f", f.psnr, f.psnr_between);
          continue;
        }
        const FitScore f = FitAndScore(m, KeptAt(*r, t));
        std::printf(" %6.2f/%6.2f", f.psnr, f.psnr_between);
      }
      if (!chosen.empty()) std::printf("   (auto alpha%s)", chosen.c_str());
      std::printf("   (median N_i %u, subsample %.3fs)\n", r->median_initial_count, sec);
      std::fflush(stdout);
    }
  }
  return 0;
}

// One level against two levels (SubsampleOptions::two_level, forced by a
// neighbour-list budget between the alpha = 1 lists and the lists at the
// automatic alpha) at the encoder's settings: automatic alpha, min_density.
int TwoLevelTable() {
  const Model& m = Bunny();
  if (!m.ok) return 1;
  std::printf("%7s | %-34s | %-34s\n", "target", "one level: alpha kept psnr/betw s",
              "two levels: alpha kept psnr/betw s");
  for (uint32_t target : {360u, 1000u, 2000u, 3000u}) {
    std::printf("%7u |", target);
    for (int levels = 1; levels <= 2; ++levels) {
      SubsampleOptions o;
      o.target_points = target;
      if (levels == 2) o.max_neighbour_list_bytes = 3u << 20;  // alpha 1 fits, > 1.2 not
      const auto t0 = std::chrono::steady_clock::now();
      auto r = Subsample(m.points, m.kmax, o);
      const double sec = Seconds(t0);
      if (!r.ok()) return 1;
      const bool two = r->second_level_begin < r->removal_order.size();
      const FitScore f = FitAndScore(m, r->kept);
      std::printf(" %5.2f %5zu %6.2f/%6.2f %5.3f%s |", r->alpha, r->kept.size(), f.psnr,
                  f.psnr_between, sec, levels == 2 && !two ? " (1 level)" : "");
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}

// MPU build / evaluation split and tree size on the bunny, for tuning.
int CurvatureStats() {
  auto cloud = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
  if (!cloud.ok()) return 1;
  MpuOptions o;
  if (const char* e = std::getenv("MPU_MAX_ERROR")) o.max_error = std::atof(e);
  if (const char* e = std::getenv("MPU_MAX_FIT")) o.max_fit_points = std::atoi(e);
  const auto t0 = std::chrono::steady_clock::now();
  auto mpu = MpuImplicit::Build(cloud->positions, cloud->normals, o);
  if (!mpu.ok()) return 1;
  const double build = Seconds(t0);
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<double> kmax;
  for (const Vec3& p : cloud->positions) {
    const ImplicitJet jet = mpu->Evaluate(p);
    auto k = CurvaturesFromJet(jet.gradient, jet.hessian);
    kmax.push_back(k.ok() ? MaxAbsCurvature(*k) : 0.0);
  }
  const double eval = Seconds(t1);
  std::sort(kmax.begin(), kmax.end());
  std::printf("max_error %g: build %.3f s, evaluate %.3f s, %zu cells, %zu leaves, "
              "median max|k| %.2f /m\n",
              o.max_error, build, eval, mpu->cell_count(), mpu->leaf_count(),
              kmax[kmax.size() / 2]);
  return 0;
}

// FNV-1a over the removal order, the cost bits and the kept set, for a
// before/after comparison of optimizations that must not change the run.
int OrderHash() {
  const Model& m = Bunny();
  if (!m.ok) return 1;
  struct Case {
    const char* name;
    SubsampleOptions o;
  };
  std::vector<Case> cases;
  auto add = [&](const char* name, double alpha, uint32_t target, bool min_density,
                 uint64_t budget) {
    SubsampleOptions o;
    o.alpha = alpha;
    o.target_points = target;
    o.min_density = min_density;
    if (budget != 0) o.max_neighbour_list_bytes = budget;
    cases.push_back({name, o});
  };
  const uint32_t tenth = static_cast<uint32_t>((m.points.size() + 9) / 10);
  add("alpha 1, 10%, no min density", 1.0, tenth, false, 0);
  add("alpha 2.5, 10%, no min density", 2.5, tenth, false, 0);
  add("auto alpha, 10% (encoder)", 0, tenth, true, 0);
  add("auto alpha, 2000", 0, 2000, true, 0);
  add("auto alpha, 360 (two levels)", 0, 360, true, 0);
  add("alpha 1, minimal density", 1.0, 0, true, 0);
  add("alpha 1.5, 10%, grid mode", 1.5, tenth, false, 1);
  for (const Case& c : cases) {
    auto r = Subsample(m.points, m.kmax, c.o);
    if (!r.ok()) {
      std::printf("%-32s %s\n", c.name, r.status().ToString().c_str());
      return 1;
    }
    Fnv1a fnv;
    auto mix = [&](uint64_t v) { fnv.Add(v, 8); };
    for (uint32_t i : r->removal_order) mix(i);
    for (double c : r->removal_cost) {
      uint64_t bits;
      std::memcpy(&bits, &c, 8);
      mix(bits);
    }
    for (uint32_t i : r->kept) mix(i);
    mix(r->second_level_begin);
    std::printf("%-32s removed %6zu kept %6zu alpha %.6f sigma %.9g hash %016llx\n", c.name,
                r->removal_order.size(), r->kept.size(), r->alpha, r->sigma,
                static_cast<unsigned long long>(fnv.h));
  }
  return 0;
}

// A model of the shared data (../shared/data) or a generated one.
struct Input {
  std::string name;
  std::vector<Vec3> positions, normals;
  std::vector<std::array<uint32_t, 3>> triangles;
};

// The shared models, the generated adaptive blob ("blob", 62,000 points) and,
// with `peanut`, the corpus's generated adaptive shape (builtin:adaptive,
// "adaptive"), restricted to the comma list of env MODELS when set.
std::vector<Input> LoadInputs(bool peanut) {
  const std::string only = std::getenv("MODELS") ? std::getenv("MODELS") : "";
  auto wanted = [&](const std::string& name) {
    if (only.empty()) return true;
    return ("," + only + ",").find("," + name + ",") != std::string::npos;
  };
  std::vector<Input> inputs;
  for (const char* name : {"bunny", "igea", "beetle-alt", "alligator", "cow", "spot", "teapot"}) {
    if (!wanted(name)) continue;
    PlyReadOptions ro;
    ro.keep_triangles = true;
    auto c = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/" + name + ".ply", ro);
    if (!c.ok() || c->normals.size() != c->positions.size()) {
      std::fprintf(stderr, "%s: not readable, skipped\n", name);
      continue;
    }
    inputs.push_back({name, std::move(c->positions), std::move(c->normals), std::move(c->triangles)});
  }
  if (wanted("blob")) {
    shapes::AdaptiveBlob b = shapes::MakeAdaptiveBlob(62000);
    inputs.push_back({"blob", std::move(b.positions), std::move(b.normals), {}});
  }
  if (peanut && wanted("adaptive")) {
    auto c = tools::GenerateShape("adaptive");
    if (c.ok()) {
      inputs.push_back({"adaptive", std::move(c->positions), std::move(c->normals),
                        std::move(c->triangles)});
    }
  }
  return inputs;
}

// Issue 15 item 5: removals per CPU second of the encoder's own subsampling
// path, as csrbf-enc --points COUNT runs it by default: screening,
// PrepareSelection (curvature; not timed), then SelectPoints once per
// candidate density exponent (kCandidateDensityExponents: automatic alpha
// with its probe, min_density, meet_target, decrowding), timed together in
// thread CPU time (median of env REPS runs, default 3). Removals: input
// points minus kept points, summed over the candidates; the alpha each
// candidate ran at is printed beside its kept count. Every shared model,
// the blob and builtin:adaptive at 2k / 5k / 10k points (those below 80% of
// the model). The hash (FNV-1a of every candidate's kept set) must not
// change with an optimization that keeps the results.
int RateTable() {
  const int reps = std::getenv("REPS") ? std::max(1, std::atoi(std::getenv("REPS"))) : 3;
  auto thread_cpu = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  std::printf("%-10s %6s %6s %-26s %9s %8s %10s %16s\n", "model", "n", "count",
              "kept (alpha) per exponent", "removals", "cpu_s", "removals/s", "hash");
  for (const Input& in : LoadInputs(true)) {
    EncodeOptions opt;
    EncodeReport rep;
    const encode_internal::ScreenedInput screened =
        encode_internal::ScreenInput(in.positions, in.normals, opt, &rep);
    const size_t n = screened.positions.size();
    std::optional<encode_internal::Selection> sel;
    for (uint32_t count : {2000u, 5000u, 10000u}) {
      if (static_cast<double>(count) >= 0.8 * static_cast<double>(n)) continue;
      const uint32_t size = encode_internal::SelectionSize(opt, n, count);
      if (!sel || sel->normalized.size() != size) {
        auto s = encode_internal::PrepareSelection(screened.positions, screened.normals, opt, &rep,
                                                   size);
        if (!s.ok()) {
          std::printf("%s: %s\n", in.name.c_str(), s.status().ToString().c_str());
          return 1;
        }
        sel = std::move(*s);
      }
      auto rec_or = RecommendedSupportSize(sel->normalized);
      if (!rec_or.ok()) return 1;
      const double rec = *rec_or;
      // One encode per count: its own cache (Selection::subsample_cache).
      std::vector<double> cpu(static_cast<size_t>(reps));
      uint64_t removals = 0;
      Fnv1a hash;
      std::string kept_sizes;
      for (int r = 0; r < reps; ++r) {
        double total = 0;
        sel->subsample_cache = std::make_shared<SubsampleCache>();
        for (double e : encode_internal::kCandidateDensityExponents) {
          EncodeOptions o = opt;
          o.density_exponent = e;
          o.target_points = count;
          const double c0 = thread_cpu();
          auto kept = encode_internal::SelectPoints(*sel, o, 0, &rep);
          total += thread_cpu() - c0;
          if (!kept.ok()) {
            std::printf("%s: %s\n", in.name.c_str(), kept.status().ToString().c_str());
            return 1;
          }
          if (r > 0) continue;
          removals += sel->normalized.size() - kept->size();
          for (uint32_t i : *kept) hash.Add(i, 4);
          // alpha = sigma / sigma_rec, both in the selection's units.
          const double alpha = sel->transform.ApplyLength(rep.sigma_subsample) / rec;
          char buf[48];
          std::snprintf(buf, sizeof buf, "%s%zu (%.2f)", kept_sizes.empty() ? "" : " ",
                        kept->size(), alpha);
          kept_sizes.append(buf);
        }
        cpu[static_cast<size_t>(r)] = total;
      }
      std::sort(cpu.begin(), cpu.end());
      const double median = cpu[cpu.size() / 2];
      std::printf("%-10s %6zu %6u %-26s %9llu %8.4f %10.0f %016llx\n", in.name.c_str(), n, count,
                  kept_sizes.c_str(), static_cast<unsigned long long>(removals), median,
                  static_cast<double>(removals) / median, static_cast<unsigned long long>(hash.h));
      std::fflush(stdout);
    }
  }
  return 0;
}

// Item 4 of issue 15: our subsampling against a uniform random subset of the
// same size, every subset encoded by the encoder's own EncodeKept with the
// library defaults (C2, beta 1.5, V12 N8), on every model of ../shared/data
// and the generated adaptive blob, at 2k / 5k / 10k points (those below 80%
// of the model). Ours: the encoder's selection (automatic alpha,
// min_density, meet_target, kept points smoothed onto the MPU surface) at
// each density_exponent of env EXPONENTS (comma list; default 0,0.5), and
// Encode itself with the paper's cost and with the automatic choice (the
// default; sel_s its subsampling wall time, then the CPU seconds of an
// Encode without the exact measurement);
// random: UniformSubset, unsmoothed as in csrbf-bench's Figure 4, and
// smoothed like ours. Figures: the exact forward RMS PSNR (exact_error.h),
// the paper's Taubin PSNR (eq. 5), file bytes, selection CPU seconds. The
// exact figure is measured on at most 30,000 input points
// (ExactErrorOptions::max_forward_points) with a mesh at resolution 128
// (the fallback search only). Env MODELS: comma list of model names to
// restrict to (file stems, "blob").
int DensityTable() {
  std::vector<double> exponents = {0, 0.5};
  if (const char* e = std::getenv("EXPONENTS")) exponents = ParseList(e);
  const std::vector<Input> inputs = LoadInputs(false);
  std::printf("%-10s %6s %-16s %8s %8s %8s %7s %6s\n", "model", "count", "method", "fwd_rms",
              "taubin", "bytes", "points", "sel_s");
  for (const Input& in : inputs) {
    const double peak = BoundingBoxDiagonal(in.positions);
    EncodeOptions base;
    EncodeReport prep_rep;
    auto sel = encode_internal::PrepareSelection(in.positions, in.normals, base, &prep_rep);
    if (!sel.ok()) {
      std::printf("%s: %s\n", in.name.c_str(), sel.status().ToString().c_str());
      continue;
    }
    auto row = [&](uint32_t count, const std::string& method, std::span<const uint32_t> kept,
                   const EncodeOptions& o, const encode_internal::Selection* s, double sel_s) {
      EncodeReport rep;
      auto file = encode_internal::EncodeKept(in.positions, in.normals, kept, o, &rep, s, peak);
      if (!file.ok()) {
        std::printf("%-10s %6u %-16s failed: %s\n", in.name.c_str(), count, method.c_str(),
                    file.status().ToString().c_str());
        return;
      }
      double fwd = NAN;
      auto decoded = DecodeFile(*file);
      if (decoded.ok()) {
        auto f = decoded->MakeImplicit();
        if (f.ok()) {
          ExactErrorOptions eo = TableExactOptions();
          eo.peak = peak;
          eo.threads = 1;
          auto ex = MeasureExactError(*f, decoded->positions,
                                      {in.positions, in.normals, in.triangles}, eo);
          if (ex.ok()) fwd = ex->forward.rms_psnr_db;
        }
      }
      std::printf("%-10s %6u %-16s %8.2f %8.2f %8llu %7u %6.3f\n", in.name.c_str(), count,
                  method.c_str(), fwd, rep.psnr_db, static_cast<unsigned long long>(rep.file_bytes),
                  rep.points, sel_s);
      std::fflush(stdout);
    };
    const uint32_t n = static_cast<uint32_t>(in.positions.size());
    for (uint32_t count : {2000u, 5000u, 10000u}) {
      if (count > 0.8 * n) continue;
      for (double e : exponents) {
        EncodeOptions o;
        o.density_exponent = e;
        EncodeReport rep;
        const std::clock_t c0 = std::clock();
        auto kept = encode_internal::SelectPoints(*sel, o, count, &rep);
        const double sel_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        if (!kept.ok()) {
          std::printf("%s: %s\n", in.name.c_str(), kept.status().ToString().c_str());
          continue;
        }
        char method[32];
        std::snprintf(method, sizeof method, "ours e=%.2g", e);
        row(count, method, *kept, o, &*sel, sel_s);
      }
      // What csrbf-enc --points count gives: Encode with the paper's cost
      // (the former default) and with the automatic choice (the default).
      for (double e : {0.0, -1.0}) {
        EncodeOptions o;
        o.target_points = count;
        o.density_exponent = e;
        o.exact_error = TableExactOptions();
        // CPU seconds of the encode alone: a run without the exact
        // measurement (the same file).
        o.measure_exact_error = false;
        const std::clock_t c0 = std::clock();
        auto timed = Encode(in.positions, in.normals, o, nullptr);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        if (!timed.ok()) continue;
        o.measure_exact_error = true;
        EncodeReport rep;
        auto file = Encode(in.positions, in.normals, o, &rep);
        if (!file.ok()) {
          std::printf("%s: %s\n", in.name.c_str(), file.status().ToString().c_str());
          continue;
        }
        char method[40];
        std::snprintf(method, sizeof method, e < 0 ? "Encode auto(%.1f)" : "Encode paper", rep.density_exponent);
        std::printf("%-10s %6u %-16s %8.2f %8.2f %8llu %7u %6.3f  encode %.2f s CPU\n",
                    in.name.c_str(), count, method,
                    rep.exact_measured ? rep.exact.forward.rms_psnr_db : NAN, rep.psnr_db,
                    static_cast<unsigned long long>(rep.file_bytes), rep.points, rep.t_subsample,
                    cpu);
        std::fflush(stdout);
      }
      const std::vector<uint32_t> random = encode_internal::UniformSubset(n, count);
      row(count, "random", random, base, nullptr, 0);
      row(count, "random smoothed", random, base, &*sel, 0);
    }
  }
  return 0;
}

// What a change of the encoder's selection does to its files: Encode with
// the defaults (both candidate density exponents, the higher paper PSNR
// kept) at the corpus sizes (2k / 5k / 10k points, or 10% / 25% / 50% of a
// model under 20,000 points) on every shared model, the blob and every
// generated shape (tools/common/builtin_shapes.h); the exact forward RMS
// PSNR (at most 30,000 input points, mesh 128 for the fallback search),
// the paper's PSNR, the chosen exponent, bytes and an FNV-1a of the file
// (equal: the same file). Env MODELS: comma list of names to restrict to.
int EncodeTable() {
  std::vector<Input> inputs = LoadInputs(true);
  const std::string only = std::getenv("MODELS") ? std::getenv("MODELS") : "";
  for (const std::string& g : tools::BuiltinShapes()) {
    if (g == "adaptive") continue;  // LoadInputs' "adaptive"
    if (!only.empty() && ("," + only + ",").find("," + g + ",") == std::string::npos) continue;
    auto c = tools::GenerateShape(g);
    if (c.ok()) {
      inputs.push_back({g, std::move(c->positions), std::move(c->normals), std::move(c->triangles)});
    }
  }
  std::printf("%-10s %6s %6s %4s %8s %8s %8s %16s\n", "model", "n", "count", "exp", "fwd_rms",
              "taubin", "bytes", "file_hash");
  for (const Input& in : inputs) {
    const size_t n = in.positions.size();
    std::vector<uint32_t> counts;
    if (n < 20000) {
      for (double f : {0.1, 0.25, 0.5}) counts.push_back(static_cast<uint32_t>(std::lround(f * n)));
    } else {
      counts = {2000, 5000, 10000};
    }
    for (uint32_t count : counts) {
      EncodeOptions o;
      o.target_points = count;
      o.measure_exact_error = true;
      o.exact_error = TableExactOptions();
      o.exact_error.threads = 1;
      o.input_triangles = in.triangles;
      EncodeReport rep;
      auto file = Encode(in.positions, in.normals, o, &rep);
      if (!file.ok()) {
        std::printf("%-10s %6zu %6u failed: %s\n", in.name.c_str(), n, count,
                    file.status().ToString().c_str());
        continue;
      }
      Fnv1a hash;
      for (uint8_t b : *file) hash.Add(b, 1);
      std::printf("%-10s %6zu %6u %4.1f %8.3f %8.3f %8zu %016llx\n", in.name.c_str(), n, count,
                  rep.density_exponent, rep.exact_measured ? rep.exact.forward.rms_psnr_db : NAN,
                  rep.psnr_db, file->size(), static_cast<unsigned long long>(hash.h));
      std::fflush(stdout);
    }
  }
  return 0;
}

void BM_CurvatureBunny(benchmark::State& state) {
  const Model& m = Bunny();
  if (!m.ok) {
    state.SkipWithError("bunny.ply not readable");
    return;
  }
  for (auto _ : state) {
    auto k = EstimateCurvatures(m.points, m.normals, MpuOptions{});
    benchmark::DoNotOptimize(k);
  }
  state.counters["points/s"] = benchmark::Counter(
      static_cast<double>(m.points.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CurvatureBunny)->Unit(benchmark::kMillisecond);

// Subsample(m, o) once per iteration; counters: removals per CPU second
// (of the result's removal order; automatic alpha's probe run is timed but
// not counted) and the alpha used.
void TimeSubsample(benchmark::State& state, const Model& m, const SubsampleOptions& o) {
  if (!m.ok) {
    state.SkipWithError("model not available (bunny.ply unreadable or curvature failed)");
    return;
  }
  size_t removed = 0;
  for (auto _ : state) {
    auto r = Subsample(m.points, m.kmax, o);
    removed = r->removal_order.size();
    state.counters["alpha"] = r->alpha;
    benchmark::DoNotOptimize(r);
  }
  state.counters["removed/s"] = benchmark::Counter(static_cast<double>(removed),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}

// A fixed alpha, to 10%, min_density off.
SubsampleOptions FixedAlphaTenPercent(double alpha) {
  SubsampleOptions o;
  o.target_ratio = 0.1;
  o.min_density = false;
  o.alpha = alpha;
  return o;
}

// The encoder's settings: automatic alpha (probe run included),
// min_density, meet_target. Everything from points + curvatures in to
// removal order out is timed.
SubsampleOptions EncoderTenPercent() {
  SubsampleOptions o;
  o.target_ratio = 0.1;
  o.meet_target = true;
  return o;
}

void BM_SubsampleBunnyTenPercent(benchmark::State& state) {
  TimeSubsample(state, Bunny(), FixedAlphaTenPercent(static_cast<double>(state.range(0)) / 10.0));
}
BENCHMARK(BM_SubsampleBunnyTenPercent)->Arg(10)->Arg(25)->Unit(benchmark::kMillisecond);

void BM_SubsampleBunnyTenPercentAuto(benchmark::State& state) {
  TimeSubsample(state, Bunny(), EncoderTenPercent());
}
BENCHMARK(BM_SubsampleBunnyTenPercentAuto)->Unit(benchmark::kMillisecond);

// The generated adaptive blob (density 1..100, ~62,000 points), as the two
// bunny cases above at alpha 1; Arg: SubsampleOptions::crowded_neighbours
// (0 = the paper's run without decrowding, 128 = the default).
// Alpha 1 to 10% on m with crowded_neighbours = the case's argument.
void TimeAlphaOneCrowded(benchmark::State& state, const Model& m) {
  SubsampleOptions o = FixedAlphaTenPercent(1.0);
  o.crowded_neighbours = static_cast<uint32_t>(state.range(0));
  TimeSubsample(state, m, o);
}

void BM_SubsampleAdaptiveTenPercent(benchmark::State& state) {
  TimeAlphaOneCrowded(state, Adaptive());
}
BENCHMARK(BM_SubsampleAdaptiveTenPercent)->Arg(0)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_SubsampleAdaptiveTenPercentAuto(benchmark::State& state) {
  SubsampleOptions o = EncoderTenPercent();
  o.crowded_neighbours = static_cast<uint32_t>(state.range(0));
  TimeSubsample(state, Adaptive(), o);
}
BENCHMARK(BM_SubsampleAdaptiveTenPercentAuto)->Arg(0)->Arg(128)->Unit(benchmark::kMillisecond);

// builtin:adaptive (issue 15 item 5's shape), as the bunny cases: alpha 1
// to 10%, and the encoder's settings. Arg: crowded_neighbours (128 = the
// default, under which its lists at alpha 1, visit-weighted 49, are not
// decrowded; 32 decrowds them, changing the kept set).
void BM_SubsamplePeanutTenPercent(benchmark::State& state) {
  TimeAlphaOneCrowded(state, Peanut());
}
BENCHMARK(BM_SubsamplePeanutTenPercent)->Arg(128)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_SubsamplePeanutTenPercentAuto(benchmark::State& state) {
  TimeSubsample(state, Peanut(), EncoderTenPercent());
}
BENCHMARK(BM_SubsamplePeanutTenPercentAuto)->Unit(benchmark::kMillisecond);

// Curvature + subsampling + fit to 5,000 points (the "under 1 s" target).
void BM_PipelineBunny5000(benchmark::State& state) {
  const Model& m = Bunny();
  if (!m.ok) {
    state.SkipWithError("bunny.ply not readable");
    return;
  }
  MpuOptions mo;
  mo.threads = 2;
  for (auto _ : state) {
    auto k = EstimateCurvatures(m.points, m.normals, mo);
    const std::vector<double> kmax = MaxAbsCurvatures(*k);
    SubsampleOptions o;
    o.target_points = 5000;
    o.min_density = false;
    auto r = Subsample(m.points, kmax, o);
    std::vector<Vec3> pos, nor;
    for (uint32_t i : r->kept) {
      pos.push_back(m.points[i]);
      nor.push_back(m.normals[i]);
    }
    const double sigma = 1.5 * *RecommendedSupportSize(pos);
    const double delta = DefaultDelta(pos, sigma);
    auto centers = BuildCenters(pos, nor, delta);
    auto targets = BuildTargets(pos.size(), delta);
    FitOptions fo;
    fo.sigma = sigma;
    auto lambda = SolveCsrbf(*centers, *targets, fo, nullptr);
    benchmark::DoNotOptimize(lambda);
  }
}
BENCHMARK(BM_PipelineBunny5000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csrbf

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--psnr-table") == 0) return csrbf::PsnrTable();
  if (argc >= 2 && std::strcmp(argv[1], "--two-level-table") == 0) return csrbf::TwoLevelTable();
  if (argc >= 2 && std::strcmp(argv[1], "--order-hash") == 0) return csrbf::OrderHash();
  if (argc >= 2 && std::strcmp(argv[1], "--rate-table") == 0) return csrbf::RateTable();
  if (argc >= 2 && std::strcmp(argv[1], "--density-table") == 0) return csrbf::DensityTable();
  if (argc >= 2 && std::strcmp(argv[1], "--encode-table") == 0) return csrbf::EncodeTable();
  if (argc >= 2 && std::strcmp(argv[1], "--curvature-stats") == 0) {
    return csrbf::CurvatureStats();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
