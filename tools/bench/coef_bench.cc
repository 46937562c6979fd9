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
//                                   fitted golden vector (tests/coef/coef_golden_test.cc)
//
// The coefficients come from tools/bench/coef_data.h (the recipe of the
// issue: C2, sigma = 2 x mean 10th-neighbour distance, delta = half the mean
// nearest-neighbour distance).
#include <benchmark/benchmark.h>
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
  auto f = Implicit::Create(Kernel::kC2, d.sigma, d.centers, lambda);
  if (!f.ok()) return NAN;
  return MeasureQuality(*f, d.original, BoundingBoxDiagonal(d.original)).psnr_db;
}

void PrintReport() {
  for (auto [model, n] : {std::pair<const char*, size_t>{"bunny", 2000}, {"bunny", 5000},
                          {"bunny", 10000}, {"igea", 5000}}) {
    const bench::CoefData& d = Data(n, model);
    if (d.lambda.empty()) {
      std::printf("%s.ply not found or fit failed; skipped\n", model);
      continue;
    }
    const size_t m = d.lambda.size();
    std::printf("\n== %s, N = %zu (%zu coefficients), sigma %.6g, delta %.6g ==\n", model, n, m,
                d.sigma, d.delta);
    std::printf("baseline raw float32              32.000\n");
    std::printf("baseline zstd -19                 %.3f\n",
                Bpc(ZstdSize(RawBytes(d.lambda, false), 19), m));
    std::printf("baseline shuffle + zstd -19       %.3f\n",
                Bpc(ZstdSize(RawBytes(d.lambda, true), 19), m));
    auto run = [&](const char* name, CoefficientCoding c, bool psnr) {
      std::vector<float> decoded;
      auto enc = EncodeCoefficients(c, d.lambda, d.positions, &decoded);
      if (!enc.ok()) {
        std::printf("%-33s error %s\n", name, enc.status().ToString().c_str());
        return;
      }
      auto dec = DecodeCoefficients(c, uint32_t(n), d.positions, *enc, 0);
      const bool same = dec.ok() && std::memcmp(dec->data(), decoded.data(), 4 * m) == 0;
      double max_rel = 0, peak = 0;
      for (size_t i = 0; i < m; ++i) {
        max_rel = std::max(max_rel, std::fabs(double(decoded[i]) - double(d.lambda[i])));
        peak = std::max(peak, std::fabs(double(d.lambda[i])));
      }
      std::printf("%-33s %.3f bits/coef  %.3f bits/point%s", name, Bpc(enc->size(), m),
                  2 * Bpc(enc->size(), m), same ? "" : "  DECODE MISMATCH");
      if (psnr) std::printf("  max|err|/max|l| %.2e  PSNR %.3f dB", max_rel / peak, Psnr(d, decoded));
      std::printf("\n");
    };
    run("csrbf zstd mode (level 3)", {CoefficientMode::kLosslessZstd, 0, 0}, false);
    for (int k = 0; k <= 8; ++k) {
      const std::string name = "csrbf PPM k=" + std::to_string(k);
      run(name.c_str(), {CoefficientMode::kLosslessPpm, 0, k}, false);
    }
    std::printf("float32 lambda (lossless)         PSNR %.3f dB; binary64 solution PSNR %.3f dB\n",
                Psnr(d, d.lambda), [&] {
                  auto f = Implicit::Create(Kernel::kC2, d.sigma, d.centers, d.lambda64);
                  return f.ok() ? MeasureQuality(*f, d.original, BoundingBoxDiagonal(d.original))
                                      .psnr_db
                                : NAN;
                }());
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
    case 0: return {CoefficientMode::kLosslessPpm, 0, 0};
    case 1: return {CoefficientMode::kLosslessPpm, 0, 1};
    case 2: return {CoefficientMode::kLosslessPpm, 0, 2};
    case 3: return {CoefficientMode::kLosslessZstd, 0, 0};
    case 4: return {CoefficientMode::kLossyUniform, 12, 0};
    default: return {CoefficientMode::kLossyAdaptive, 14, 0};
  }
}
const char* kCodingNames[] = {"ppm_k0", "ppm_k1", "ppm_k2", "zstd", "uniform_B12", "adaptive_B14"};

void BM_Encode(benchmark::State& state) {
  const bench::CoefData& d = Data(size_t(state.range(1)));
  if (d.lambda.empty()) return state.SkipWithError("no bunny data");
  const CoefficientCoding c = CodingFor(state.range(0));
  size_t bytes = 0;
  for (auto _ : state) {
    auto enc = EncodeCoefficients(c, d.lambda, d.positions, nullptr);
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
  auto enc = EncodeCoefficients(c, d.lambda, d.positions, nullptr);
  for (auto _ : state) {
    auto dec = DecodeCoefficients(c, uint32_t(d.positions.size()), d.positions, *enc, 0);
    benchmark::DoNotOptimize(dec);
  }
  state.SetLabel(kCodingNames[state.range(0)]);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(4 * d.lambda.size()));
  state.counters["us_per_1000_coef"] = benchmark::Counter(
      double(state.iterations()) * double(d.lambda.size()) / 1000.0,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_Encode)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {5000}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decode)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {5000}})->Unit(benchmark::kMicrosecond);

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
