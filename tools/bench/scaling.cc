// Scaling: encoder time and peak memory for generated inputs of growing
// size. Each (size, count) runs in its own child process (this binary with
// the hidden --scaling-child N COUNT flag), so the peak RSS and the CPU time
// (wait4) are that run's alone. The input is a sampled torus (analytic
// normals) with scanner-like noise along the normal, so that the MPU fit
// meets what a scan gives it (a noise-free torus passes its error test
// early). The counts: 1% of the input (every size), 10% (up to 10^6: at 10^7
// that is a fit of 1M points, 2M centers, beyond what the solver is sized
// for), the small fixed counts 10 and 5,000 points, and the encoder's
// default (EncodeOptions::default_points).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tools/bench/sections.h"
#include "tools/bench/subprocess.h"

namespace csrbf::bench {
namespace {

// Noise along the normal, as a fraction of the torus tube radius 0.35:
// 0.002 in model units, 0.05% of the bounding-box diagonal (a careful scan;
// the bunny's is about 0.1%).
constexpr double kNoise = 0.002;

// A deterministic offset in [-1, 1] with a bell-shaped distribution (the
// mean of three uniforms, rescaled), the same on every machine.
double Jitter(uint64_t i) {
  double sum = 0;
  for (uint64_t k = 0; k < 3; ++k) {
    uint64_t z = (i * 3 + k + 1) * 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    sum += double(z >> 11) * 0x1.0p-53;
  }
  return 2.0 * sum / 3.0 - 1.0;
}

// "1%", "10%", "10", "5000" or "default".
bool ApplyCount(const std::string& count, uint64_t n, EncodeOptions* o) {
  if (count == "default") return true;
  char* end = nullptr;
  const double v = std::strtod(count.c_str(), &end);
  if (end == count.c_str() || !(v > 0)) return false;
  if (*end == '%' && end[1] == 0 && v <= 100) {
    o->target_ratio = v / 100.0;
    return true;
  }
  if (*end != 0 || v >= double(n)) return false;
  o->target_points = uint32_t(v);
  return true;
}

}  // namespace

int RunScalingChild(uint64_t n, const std::string& count) {
  std::vector<Vec3> p, nn;
  const auto t0 = std::chrono::steady_clock::now();
  GenerateTorus(size_t(n), &p, &nn);
  for (size_t i = 0; i < p.size(); ++i) p[i] = p[i] + (kNoise * Jitter(i)) * nn[i];
  const double t_gen =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EncodeOptions o;
  if (!ApplyCount(count, n, &o)) {
    std::printf("ERROR bad count '%s'\n", count.c_str());
    return 1;
  }
  o.measure_quality = false;
  EncodeReport rep;
  auto out = Encode(p, nn, o, &rep);
  if (!out.ok()) {
    std::printf("ERROR %s\n", out.status().ToString().c_str());
    return 1;
  }
  std::printf("OK %llu %.6f %.6f %.6f %.6f %.6f %llu %u %u\n", (unsigned long long)n, t_gen,
              rep.t_total, rep.t_curvature, rep.t_subsample, rep.t_fit,
              (unsigned long long)rep.file_bytes, rep.points, rep.selection_points);
  return 0;
}

Status RunScaling(const BenchConfig& c, Report* r) {
  r->BeginSection("scaling", "Scaling: encoder time and peak memory against input size");
  Table t{"scaling",
          "Generated noisy torus, encoded with the defaults and a count, one child process per "
          "run",
          {"input_points", "count", "kept_points", "selection_points", "encode_s", "cpu_s",
           "curvature_s", "subsample_s", "fit_s", "file_bytes", "peak_rss_MB",
           "cpu_us_per_input_point"},
          {}};
  SvgPlot tp({"Encoder CPU time and peak memory vs input size", "input points",
              "CPU seconds / MB", true, true});
  PlotSeries st{"CPU seconds (1%)", {}, {}}, sm{"peak RSS [MB] (1%)", {}, {}};
  PlotSeries s10{"CPU seconds (10 points)", {}, {}}, s5k{"CPU seconds (5,000 points)", {}, {}};
  std::string notes;
  for (const char* count : {"1%", "10%", "10", "5000", "default"}) {
    const std::string cs = count;
    for (uint64_t n : c.scaling_sizes) {
      if (cs == "10%" && n > 1000000) continue;  // a 1M-point fit: see the header
      if (cs != "1%" && cs != "10%" && cs != "default" && std::strtod(count, nullptr) >= double(n))
        continue;
      auto p = RunProcess({c.self_exe, "--scaling-child", std::to_string(n), cs}, true);
      if (!p.ok() || p->exit_code != 0) {
        notes += "Size " + std::to_string(n) + " at " + cs +
                 " failed: " + (p.ok() ? p->output : p.status().ToString()) + " ";
        continue;
      }
      std::istringstream in(p->output);
      std::string tag;
      unsigned long long nn = 0, bytes = 0;
      unsigned kept = 0, selection = 0;
      double tg = 0, tt = 0, tcv = 0, tsb = 0, tf = 0;
      in >> tag >> nn >> tg >> tt >> tcv >> tsb >> tf >> bytes >> kept >> selection;
      if (tag != "OK") {
        notes += "Size " + std::to_string(n) + ": unexpected child output. ";
        continue;
      }
      const double mb = double(p->max_rss_kb) / 1024.0;
      t.AddRow({std::to_string(n), cs, std::to_string(kept),
                selection ? std::to_string(selection) : "-", FormatNumber(tt, 2),
                FormatNumber(p->cpu_seconds, 2), FormatNumber(tcv, 2), FormatNumber(tsb, 2),
                FormatNumber(tf, 2), std::to_string(bytes), FormatNumber(mb, 1),
                FormatNumber(1e6 * p->cpu_seconds / double(n), 2)});
      if (cs == "1%") {
        st.x.push_back(double(n));
        st.y.push_back(p->cpu_seconds);
        sm.x.push_back(double(n));
        sm.y.push_back(mb);
      } else if (cs == "10") {
        s10.x.push_back(double(n));
        s10.y.push_back(p->cpu_seconds);
      } else if (cs == "5000") {
        s5k.x.push_back(double(n));
        s5k.y.push_back(p->cpu_seconds);
      }
    }
  }
  tp.Add(std::move(st));
  tp.Add(std::move(sm));
  tp.Add(std::move(s10));
  tp.Add(std::move(s5k));
  r->Text("The input is a torus (ring radius 1, tube radius 0.35) with noise of up to 0.002 "
          "along the normal (0.05% of the diagonal). Peak RSS is the child's ru_maxrss and "
          "includes the generated input (48 B/point as binary64 positions and normals); cpu_s "
          "is the child's user + system time, including the generation; the stage columns are "
          "wall-clock seconds on a shared machine. selection_points: the points curvature and "
          "subsampling saw (EncodeOptions::selection_points; '-' when nothing was "
          "subsampled). Every size is encoded to 1%, to 10% only up to 10^6 points (at 10^7 "
          "that is a 1M-point fit, 2M centers). PSNR is not measured here (measure_quality "
          "off). " + notes);
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  return r->AddPlot("scaling", tp);
}

}  // namespace csrbf::bench
