// Paper Figure 1: PSNR against point count for the four Wendland kernels at
// one support size (beta = 1.5), over the same eq. 9 subsets (alpha = 1).
#include <cmath>
#include <optional>
#include <utility>

#include "tools/bench/sections.h"

namespace csrbf::bench {

std::vector<uint32_t> CurveCounts(const Model& m, const BenchConfig& c) {
  const double n = double(m.positions.size());
  std::vector<double> fr = c.quick ? std::vector<double>{0.1, 0.25, 0.5}
                                   : std::vector<double>{0.04, 0.07, 0.1, 0.2, 0.35, 0.5};
  std::vector<uint32_t> out;
  for (double f : fr) {
    const uint32_t k = uint32_t(std::lround(f * n));
    if (k >= 32 && (out.empty() || k > out.back())) out.push_back(k);
  }
  return out;
}

std::optional<Ladder> CurveLadder(const Model& m, const std::vector<uint32_t>& counts,
                                  Report* r) {
  if (counts.empty()) {
    r->Text("Model too small for this figure.");
    return std::nullopt;
  }
  auto ladder = MakeLadder(m, 1.0, counts.front());
  if (!ladder.ok()) {
    r->Text("Subsampling failed: " + ladder.status().ToString());
    return std::nullopt;
  }
  return std::move(*ladder);
}

Status RunKernels(const Model& m, const BenchConfig& c, Report* r) {
  const std::vector<uint32_t> counts = CurveCounts(m, c);
  r->BeginSection("fig1_kernels_" + m.name, "Figure 1: PSNR against point count per kernel (" + m.name + ")");
  const std::optional<Ladder> ladder = CurveLadder(m, counts, r);
  if (!ladder) return Status::Ok();
  r->Text("Our subsampling (alpha = 1.0), the same subsets for every kernel; reconstruction "
          "support sigma = 1.5 x the recommended support size of the kept points (beta = 1.5); "
          "V = 12, N = 8 bits, default coefficient coding (lossy-adaptive, 16 bits). PSNR is the paper's eq. 5 over all " +
          std::to_string(m.positions.size()) +
          " input points; \"between centers\" leaves out the kept points themselves, where the "
          "fit interpolates and collects free zeros.");
  Table t{"fig1_kernels_" + m.name, "PSNR [dB] per kernel",
          {"kernel", "points", "psnr_db", "psnr_between_centers_db", "holes", "file_bytes", "fit_s",
           "solver"}, {}};
  SvgPlot plot({"Figure 1 (" + m.name + "): PSNR vs points, beta = 1.5", "points", "PSNR [dB]",
                false, false});
  const Kernel kernels[] = {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6};
  const char* names[] = {"C0", "C2", "C4", "C6"};
  for (int k = 0; k < 4; ++k) {
    PlotSeries s{std::string("Wendland ") + names[k], {}, {}};
    for (uint32_t count : counts) {
      EncodeOptions o;
      o.kernel = kernels[k];
      const std::vector<uint32_t> kept = KeptAt(*ladder, count);
      EncodeRow row = EncodeSubset(m, kept, o);
      if (!row.ok) {
        t.AddRow({names[k], std::to_string(count), "failed: " + row.error});
        continue;
      }
      const EncodeReport& e = row.report;
      t.AddRow({names[k], std::to_string(e.points), FormatNumber(e.psnr_db, 2),
                FormatNumber(e.psnr_between_centers_db, 2), std::to_string(e.holes),
                std::to_string(e.file_bytes), FormatNumber(e.t_fit, 3), e.solver});
      s.x.push_back(e.points);
      s.y.push_back(e.psnr_db);
    }
    plot.Add(std::move(s));
  }
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  return r->AddPlot("fig1_kernels_" + m.name, plot);
}

}  // namespace csrbf::bench
