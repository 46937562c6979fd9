// COEF stream benchmark (spec §10): rate of every mode on fitted bunny
// coefficients, the rate-distortion table of the lossy modes, and encode /
// decode throughput in MB/s of float32 input.
//
//   coef_bench                      report (bits/coefficient, PSNR) + timings
//   coef_bench --no_report          timings only
//   coef_bench --report_only        report only
//   coef_bench --dump_dir=DIR       also write DIR/coef<N>.f32 (raw little-endian
//                                   float32, array order; N = 500, 2000, 5000,
//                                   10000) for external tools and for the
//                                   fitted golden vector (tests/coef/coef_golden_test.cc),
//                                   and DIR/coef<N>.geom (sigma, delta, positions,
//                                   normals, centers as f64) for offline modelling
//
// The coefficients come from tools/bench/coef_data.h: the library pipeline
// (csrbf::Encode, C2, beta = 2, lossless coefficients, then DecodeFile), so
// they are the float32 values of real files. The baselines (zstd -19, xz -9e,
// bzip2 -9, 7-Zip PPMd, byte shuffle + zstd -19) run on the same arrays.
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <unistd.h>
#include <zstd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "csrbf/implicit.h"
#include "csrbf/psnr.h"
#include "fit/implicit/kernel_phi.h"
#include "fit/solve/assemble.h"
#include "tools/bench/coef_data.h"

namespace csrbf {
namespace {

const bench::CoefData& Data(size_t n, const char* model = "bunny") {
  static std::map<std::pair<std::string, size_t>, bench::CoefData> cache;
  const auto key = std::make_pair(std::string(model), n);
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, bench::MakeBunnyCoefficients(std::string(CSRBF_SHARED_DATA_DIR) + "/" +
                                                             model + ".ply", n)).first;
  }
  return it->second;
}

double Bpc(size_t bytes, size_t coefficients) { return 8.0 * double(bytes) / double(coefficients); }

size_t ZstdSize(const std::vector<uint8_t>& in, int level) {
  std::vector<uint8_t> out(ZSTD_compressBound(in.size()));
  return ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
}

std::vector<uint8_t> RawBytes(const std::vector<float>& v, bool shuffle) {
  std::vector<uint8_t> b(4 * v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    uint32_t u;
    std::memcpy(&u, &v[i], 4);
    for (int k = 0; k < 4; ++k) b[shuffle ? k * v.size() + i : 4 * i + k] = uint8_t(u >> (8 * k));
  }
  return b;
}

double Psnr(const bench::CoefData& d, const std::vector<float>& lambda) {
  auto f = Implicit::Create(d.kernel, d.sigma, d.centers, lambda);
  if (!f.ok()) return NAN;
  return MeasureQuality(*f, d.original, BoundingBoxDiagonal(d.original)).psnr_db;
}

// Size of `cmd`'s standard output (an external compressor run on a scratch
// file); -1 when it cannot run or exits non-zero.
long long PipeSize(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return -1;
  char buf[1 << 14];
  long long total = 0;
  for (size_t got; (got = std::fread(buf, 1, sizeof buf, p)) > 0;) total += (long long)got;
  return pclose(p) == 0 ? total : -1;
}

// The external baselines of the issue on the same bytes: xz -9e, bzip2 -9 and
// 7-Zip PPMd (best of orders 2, 4, 8, 16, 32; the size includes the 7z
// archive headers, ~130 bytes). -1 = tool missing.
struct External {
  double xz = -1, bzip2 = -1, ppmd = -1;
  int ppmd_order = 0;
};
External MeasureExternal(const std::vector<float>& lambda) {
  External e;
  char dir[] = "/tmp/coef_bench_XXXXXX";
  if (!mkdtemp(dir)) return e;
  const std::string raw = std::string(dir) + "/coef.f32";
  const std::vector<uint8_t> bytes = RawBytes(lambda, false);
  if (FILE* f = std::fopen(raw.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  const size_t m = lambda.size();
  if (long long s = PipeSize("xz -9e -c " + raw); s >= 0) e.xz = Bpc(size_t(s), m);
  if (long long s = PipeSize("bzip2 -9 -c " + raw); s >= 0) e.bzip2 = Bpc(size_t(s), m);
  for (int o : {2, 4, 8, 16, 32}) {
    const std::string arc = std::string(dir) + "/p" + std::to_string(o) + ".7z";
    const long long s = PipeSize("7z a -t7z -m0=PPMd:o=" + std::to_string(o) + ":mem=64m " + arc +
                                 " " + raw + " >/dev/null && cat " + arc);
    if (s >= 0 && (e.ppmd < 0 || Bpc(size_t(s), m) < e.ppmd)) {
      e.ppmd = Bpc(size_t(s), m);
      e.ppmd_order = o;
    }
    std::remove(arc.c_str());
  }
  std::remove(raw.c_str());
  rmdir(dir);
  return e;
}

void PrintReport() {
  for (auto [model, n] : {std::pair<const char*, size_t>{"bunny", 2000}, {"bunny", 5000},
                          {"bunny", 10000}, {"igea", 5000}}) {
    const bench::CoefData& d = Data(n, model);
    if (d.lambda.empty()) {
      std::printf("%s.ply not found or pipeline failed; skipped\n", model);
      continue;
    }
    const size_t m = d.lambda.size();
    const size_t points = d.positions.size();
    std::printf("\n== %s, target %zu points: N = %zu (%zu coefficients), sigma %.6g, delta %.6g ==\n",
                model, n, points, m, d.sigma, d.delta);
    std::printf("baseline raw float32              32.000\n");
    std::printf("baseline zstd -19                 %.3f\n",
                Bpc(ZstdSize(RawBytes(d.lambda, false), 19), m));
    const External e = MeasureExternal(d.lambda);
    auto ext = [](const char* name, double v) {
      if (v < 0) {
        std::printf("%-33s not measured (tool missing)\n", name);
      } else {
        std::printf("%-33s %.3f\n", name, v);
      }
    };
    ext("baseline xz -9e", e.xz);
    ext("baseline bzip2 -9", e.bzip2);
    if (e.ppmd >= 0) {
      std::printf("baseline 7z PPMd (best o=%-2d)      %.3f\n", e.ppmd_order, e.ppmd);
    } else {
      ext("baseline 7z PPMd", -1);
    }
    std::printf("baseline shuffle + zstd -19       %.3f\n",
                Bpc(ZstdSize(RawBytes(d.lambda, true), 19), m));
    auto run = [&](const char* name, CoefficientCoding c, bool psnr) {
      std::vector<float> decoded;
      auto enc = EncodeCoefficients(c, d.lambda, d.geometry(), &decoded);
      if (!enc.ok()) {
        std::printf("%-33s error %s\n", name, enc.status().ToString().c_str());
        return;
      }
      auto dec = DecodeCoefficients(c, uint32_t(points), d.geometry(), *enc, 0);
      const bool same = dec.ok() && std::memcmp(dec->data(), decoded.data(), 4 * m) == 0;
      const bool exact = std::memcmp(decoded.data(), d.lambda.data(), 4 * m) == 0;
      double max_rel = 0, peak = 0;
      for (size_t i = 0; i < m; ++i) {
        max_rel = std::max(max_rel, std::fabs(double(decoded[i]) - double(d.lambda[i])));
        peak = std::max(peak, std::fabs(double(d.lambda[i])));
      }
      std::printf("%-33s %.3f bits/coef  %.3f bits/point%s%s", name, Bpc(enc->size(), m),
                  2 * Bpc(enc->size(), m), same ? "" : "  DECODE MISMATCH",
                  psnr || exact ? "" : "  NOT BIT-EXACT");
      if (psnr) std::printf("  max|err|/max|l| %.2e  PSNR %.3f dB", max_rel / peak, Psnr(d, decoded));
      std::printf("\n");
    };
    run("csrbf zstd mode (level 3)", {CoefficientMode::kLosslessZstd, 0, 0}, false);
    for (int k = 0; k <= 8; ++k) {
      const std::string name = "csrbf PPM k=" + std::to_string(k) + " K=" +
                               std::to_string(kDefaultPredictionIterations);
      run(name.c_str(), {CoefficientMode::kLosslessPpm, 0, k}, false);
    }
    for (int iterations : {0, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32}) {
      const std::string name = "csrbf PPM k=1 K=" + std::to_string(iterations);
      run(name.c_str(), {CoefficientMode::kLosslessPpm, 0, 1, iterations}, false);
    }
    std::printf("float32 lambda (lossless)         PSNR %.3f dB\n", Psnr(d, d.lambda));
    for (int b = 8; b <= 20; ++b) {
      const std::string u = "lossy uniform B=" + std::to_string(b);
      run(u.c_str(), {CoefficientMode::kLossyUniform, b, 0}, true);
      const std::string a = "lossy adaptive B=" + std::to_string(b);
      run(a.c_str(), {CoefficientMode::kLossyAdaptive, b, 0}, true);
    }
  }
}

CoefficientCoding CodingFor(int64_t id) {
  switch (id) {
    case 0: return {CoefficientMode::kLosslessPpm, 0, 1, 0};
    case 1: return {CoefficientMode::kLosslessPpm, 0, 1};
    case 2: return {CoefficientMode::kLosslessPpm, 0, 1, 32};
    case 3: return {CoefficientMode::kLosslessZstd, 0, 0};
    case 4: return {CoefficientMode::kLossyUniform, 12, 0};
    case 5: return {CoefficientMode::kLossyAdaptive, 14, 0};
    // The prediction's trade-off between rate and decode time (BENCHMARKS.md, "Measurements behind the format").
    case 6: return {CoefficientMode::kLosslessPpm, 0, 1, 8};
    default: return {CoefficientMode::kLosslessPpm, 0, 1, 12};
  }
}
const char* kCodingNames[] = {"ppm_k1_K0",    "ppm_k1_K16",   "ppm_k1_K32", "zstd",
                              "uniform_B12",  "adaptive_B14", "ppm_k1_K8",  "ppm_k1_K12"};

void BM_Encode(benchmark::State& state) {
  const bench::CoefData& d = Data(size_t(state.range(1)));
  if (d.lambda.empty()) return state.SkipWithError("no bunny data");
  const CoefficientCoding c = CodingFor(state.range(0));
  size_t bytes = 0;
  for (auto _ : state) {
    auto enc = EncodeCoefficients(c, d.lambda, d.geometry(), nullptr);
    bytes = enc->size();
    benchmark::DoNotOptimize(enc);
  }
  state.SetLabel(kCodingNames[state.range(0)]);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(4 * d.lambda.size()));
  state.counters["bits_per_coef"] = Bpc(bytes, d.lambda.size());
}

void BM_Decode(benchmark::State& state) {
  const bench::CoefData& d = Data(size_t(state.range(1)));
  if (d.lambda.empty()) return state.SkipWithError("no bunny data");
  const CoefficientCoding c = CodingFor(state.range(0));
  auto enc = EncodeCoefficients(c, d.lambda, d.geometry(), nullptr);
  for (auto _ : state) {
    auto dec = DecodeCoefficients(c, uint32_t(d.positions.size()), d.geometry(), *enc, 0);
    benchmark::DoNotOptimize(dec);
  }
  state.SetLabel(kCodingNames[state.range(0)]);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(4 * d.lambda.size()));
  state.counters["us_per_1000_coef"] = benchmark::Counter(
      double(state.iterations()) * double(d.lambda.size()) / 1000.0,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The floor under any K >= 1 decode (BENCHMARKS.md, "Measurements behind the format"): the prediction's pairs
// (rho < 1 between the 2N interleaved centers of §10.12.1; the fitter's own
// assembly finds them, outside the timing) and the cheapest passes over them.
// Arg 0: the C2 kernel values from given rho; 1: one symmetric product
// y = Phi x from the upper triangle (what an iteration does at least once);
// 2: its row sums alone, the dependency chain split into four partial sums
// (half the product with no latency left to hide).
struct PairList {
  std::vector<uint64_t> start;  // row t's pairs u > t are [start[t], start[t + 1])
  std::vector<uint32_t> col;
  std::vector<double> rho;
};

PairList PairsOf(const bench::CoefData& d) {
  const size_t n = d.positions.size(), m = 2 * n;
  std::vector<Vec3> c(m);
  for (size_t i = 0; i < n; ++i) {
    c[2 * i] = d.centers[i];
    c[2 * i + 1] = d.centers[n + i];
  }
  PairList l;
  CsrbfMatrix a;
  if (!AssembleCsrbfMatrix(c, Kernel::kC2, d.sigma, /*lower_only=*/true, &a).ok()) return l;
  // Column t of the lower triangle holds rows u >= t, ascending: the
  // diagonal, then row t's pairs above it (Phi is symmetric).
  l.start.assign(m + 1, 0);
  for (size_t t = 0; t < m; ++t) {
    for (int k = a.outerIndexPtr()[t]; k < a.outerIndexPtr()[t + 1]; ++k) {
      const uint32_t u = uint32_t(a.innerIndexPtr()[k]);
      if (u <= t) continue;
      l.col.push_back(u);
      l.rho.push_back(std::sqrt(SquaredDistance(c[u], c[t])) / d.sigma);
    }
    l.start[t + 1] = l.col.size();
  }
  return l;
}

void BM_PredictionFloor(benchmark::State& state) {
  const bench::CoefData& d = Data(size_t(state.range(1)));
  if (d.lambda.empty()) return state.SkipWithError("no bunny data");
  static std::map<size_t, PairList> cache;
  if (!cache.count(d.positions.size())) cache[d.positions.size()] = PairsOf(d);
  const PairList& l = cache[d.positions.size()];
  if (l.start.empty()) return state.SkipWithError("assembly failed");
  const size_t m = l.start.size() - 1, pairs = l.col.size();
  std::vector<double> val(pairs), x(m, 1.0), y(m);
  for (size_t k = 0; k < pairs; ++k) val[k] = kernel_internal::Phi<Kernel::kC2>(l.rho[k]);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      for (size_t k = 0; k < pairs; ++k) val[k] = kernel_internal::Phi<Kernel::kC2>(l.rho[k]);
      benchmark::DoNotOptimize(val.data());
    } else if (state.range(0) == 1) {
      for (size_t t = 0; t < m; ++t) y[t] = x[t];
      for (size_t t = 0; t < m; ++t) {
        double s = y[t];
        const double xt = x[t];
        for (uint64_t k = l.start[t]; k < l.start[t + 1]; ++k) {
          s = s + val[k] * x[l.col[k]];
          y[l.col[k]] = y[l.col[k]] + val[k] * xt;
        }
        y[t] = s;
      }
      benchmark::DoNotOptimize(y.data());
    } else {
      for (size_t t = 0; t < m; ++t) {
        double s[4] = {0, 0, 0, 0};
        uint64_t k = l.start[t];
        const uint64_t e = l.start[t + 1];
        for (; k + 4 <= e; k += 4)
          for (int j = 0; j < 4; ++j) s[j] = s[j] + val[k + j] * x[l.col[k + j]];
        for (; k < e; ++k) s[0] = s[0] + val[k] * x[l.col[k]];
        y[t] = (s[0] + s[1]) + (s[2] + s[3]);
      }
      benchmark::DoNotOptimize(y.data());
    }
  }
  static const char* kNames[] = {"kernel_values", "symmetric_product", "row_sums_4_lanes"};
  state.SetLabel(kNames[state.range(0)]);
  state.counters["pairs"] = double(pairs);
  state.counters["us_per_1000_coef"] = benchmark::Counter(
      double(state.iterations()) * double(m) / 1000.0,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_Encode)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {5000}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decode)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {5000}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictionFloor)->ArgsProduct({{0, 1, 2}, {5000}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace csrbf

int main(int argc, char** argv) {
  bool report = true, timings = true;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no_report") == 0) {
      report = false;
    } else if (std::strcmp(argv[i], "--report_only") == 0) {
      timings = false;
    } else if (std::strncmp(argv[i], "--dump_dir=", 11) == 0) {
      for (size_t n : {500, 2000, 5000, 10000}) {
        const std::string path = std::string(argv[i] + 11) + "/coef" + std::to_string(n) + ".f32";
        if (FILE* f = std::fopen(path.c_str(), "wb")) {
          const auto& l = csrbf::Data(n).lambda;
          std::fwrite(l.data(), 4, l.size(), f);
          std::fclose(f);
        }
        // The decoded geometry beside it, for offline modelling experiments:
        // f64 sigma, delta, then per point x y z nx ny nz (f64, point order),
        // then the 2N rebuilt centers x y z (f64).
        if (FILE* f = std::fopen((path.substr(0, path.size() - 4) + ".geom").c_str(), "wb")) {
          const auto& d = csrbf::Data(n);
          const double head[2] = {d.sigma, d.delta};
          std::fwrite(head, 8, 2, f);
          for (size_t i = 0; i < d.positions.size(); ++i) {
            const double row[6] = {d.positions[i].x, d.positions[i].y, d.positions[i].z,
                                   d.normals[i].x,   d.normals[i].y,   d.normals[i].z};
            std::fwrite(row, 8, 6, f);
          }
          for (const csrbf::Vec3& c : d.centers) {
            const double row[3] = {c.x, c.y, c.z};
            std::fwrite(row, 8, 3, f);
          }
          std::fclose(f);
        }
      }
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (report) csrbf::PrintReport();
  if (!timings) return 0;
  int rc = int(rest.size());
  benchmark::Initialize(&rc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
