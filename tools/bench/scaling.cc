// Scaling (issue item 7): encoder time and peak memory for generated inputs
// of growing size. Each size runs in its own child process (this binary with
// the hidden --scaling-child N PERCENT flag), so the peak RSS (wait4) is that
// size's alone. The input is a sampled torus (analytic normals), encoded with
// the defaults to 1% of its points (every size) and to 10% (up to 10^6: at
// 10^7 that is a fit of 1M points, 2M centers, beyond what the solver is
// sized for; the 1% series fits 100k points there).
#include <chrono>
#include <cstdio>
#include <sstream>

#include "tools/bench/sections.h"
#include "tools/bench/subprocess.h"

namespace csrbf::bench {

int RunScalingChild(uint64_t n, int percent) {
  std::vector<Vec3> p, nn;
  const auto t0 = std::chrono::steady_clock::now();
  GenerateTorus(size_t(n), &p, &nn);
  const double t_gen =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EncodeOptions o;
  o.target_ratio = percent / 100.0;
  o.measure_quality = false;
  EncodeReport rep;
  auto out = Encode(p, nn, o, &rep);
  if (!out.ok()) {
    std::printf("ERROR %s\n", out.status().ToString().c_str());
    return 1;
  }
  std::printf("OK %llu %.6f %.6f %.6f %.6f %.6f %llu %u\n", (unsigned long long)n, t_gen,
              rep.t_total, rep.t_curvature, rep.t_subsample, rep.t_fit,
              (unsigned long long)rep.file_bytes, rep.points);
  return 0;
}

Status RunScaling(const BenchConfig& c, Report* r) {
  r->BeginSection("scaling", "Scaling: encoder time and peak memory against input size");
  Table t{"scaling", "Generated torus, encoded with the defaults, one child process per size",
          {"input_points", "target", "kept_points", "encode_s", "curvature_s", "subsample_s",
           "fit_s", "file_bytes", "peak_rss_MB", "us_per_input_point"}, {}};
  SvgPlot tp({"Encoder time and peak memory vs input size", "input points", "seconds / MB",
              true, true});
  PlotSeries st{"encode seconds (1%)", {}, {}}, sm{"peak RSS [MB] (1%)", {}, {}};
  std::string notes;
  for (int percent : {1, 10}) {
    for (uint64_t n : c.scaling_sizes) {
      if (percent == 10 && n > 1000000) continue;  // a 1M-point fit: see the header
      auto p = RunProcess(
          {c.self_exe, "--scaling-child", std::to_string(n), std::to_string(percent)}, true);
      if (!p.ok() || p->exit_code != 0) {
        notes += "Size " + std::to_string(n) + " at " + std::to_string(percent) +
                 "% failed: " + (p.ok() ? p->output : p.status().ToString()) + " ";
        continue;
      }
      std::istringstream in(p->output);
      std::string tag;
      unsigned long long nn = 0, bytes = 0;
      unsigned kept = 0;
      double tg = 0, tt = 0, tcv = 0, tsb = 0, tf = 0;
      in >> tag >> nn >> tg >> tt >> tcv >> tsb >> tf >> bytes >> kept;
      if (tag != "OK") {
        notes += "Size " + std::to_string(n) + ": unexpected child output. ";
        continue;
      }
      const double mb = double(p->max_rss_kb) / 1024.0;
      t.AddRow({std::to_string(n), std::to_string(percent) + "%", std::to_string(kept),
                FormatNumber(tt, 2), FormatNumber(tcv, 2), FormatNumber(tsb, 2),
                FormatNumber(tf, 2), std::to_string(bytes), FormatNumber(mb, 1),
                FormatNumber(1e6 * tt / double(n), 2)});
      if (percent == 1) {
        st.x.push_back(double(n));
        st.y.push_back(tt);
        sm.x.push_back(double(n));
        sm.y.push_back(mb);
      }
    }
  }
  tp.Add(std::move(st));
  tp.Add(std::move(sm));
  r->Text("Peak RSS is the child's ru_maxrss: the generated input (48 B/point as binary64 "
          "positions and normals) is included. Every size is encoded to 1%; to 10% only up to "
          "10^6 points (at 10^7 that is a 1M-point fit, 2M centers). Times are wall-clock "
          "seconds of the child on a shared machine. " + notes);
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  return r->AddPlot("scaling", tp);
}

}  // namespace csrbf::bench
