// Paper Figure 3: the distribution of the removal cost c (eq. 9) over the
// remaining points after 0, 5,000 and 15,000 removals, alpha = 1.0.
//
// The costs are recomputed here from their definition (c = N S / K over the
// points still present) rather than read from the subsampler, so the figure
// also checks the subsampler: the largest cost after k removals must be the
// cost the subsampler recorded for removal k + 1 (it removes the maximum).
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "csrbf/kernel.h"
#include "tools/bench/sections.h"

namespace csrbf::bench {
namespace {

// c_i for every point with alive[i], by a uniform hash grid of cell sigma.
std::vector<double> Costs(const Model& m, const std::vector<uint8_t>& alive, double sigma,
                          double epsilon) {
  // An exact key (21 bits per axis; normalized coordinates lie in [0, 1], so
  // a cell index needs far fewer): a hashed key could map two neighbouring
  // cells to one bucket and count its points twice.
  auto key = [](int64_t x, int64_t y, int64_t z) {
    const int64_t o = int64_t(1) << 20;
    return (uint64_t(x + o) << 42) | (uint64_t(y + o) << 21) | uint64_t(z + o);
  };
  auto cell = [&](double v) { return int64_t(std::floor(v / sigma)); };
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  const auto& p = m.normalized;
  for (uint32_t i = 0; i < p.size(); ++i)
    if (alive[i]) grid[key(cell(p[i].x), cell(p[i].y), cell(p[i].z))].push_back(i);
  std::vector<double> costs;
  for (uint32_t i = 0; i < p.size(); ++i) {
    if (!alive[i]) continue;
    const int64_t cx = cell(p[i].x), cy = cell(p[i].y), cz = cell(p[i].z);
    double n = 0, s = 0;
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (uint32_t j : it->second) {
            const double d = Norm(p[j] - p[i]);
            if (d < sigma) {
              n += 1;
              s += KernelValue(Kernel::kC2, d / sigma);
            }
          }
        }
    costs.push_back(n * s / (epsilon + m.max_abs_curvature[i]));
  }
  return costs;
}

}  // namespace

Status RunCostHistogram(const Model& m, const BenchConfig& c, Report* r) {
  const uint32_t n = uint32_t(m.positions.size());
  std::vector<uint32_t> steps = {0, 5000, 15000};
  std::string step_note = "0, 5,000 and 15,000 removals (the paper's steps)";
  if (steps.back() + 100 > n) {
    steps = {0, uint32_t(0.14 * n), uint32_t(0.42 * n)};
    step_note = "0, " + std::to_string(steps[1]) + " and " + std::to_string(steps[2]) +
                " removals (the paper's 5,000 and 15,000 scaled to this smaller model)";
  }
  r->BeginSection("fig3_cost_" + m.name, "Figure 3: distribution of the cost c (" + m.name + ")");
  // One removal past the last step, so its "next removal" is recorded too.
  auto ladder = MakeLadder(m, 1.0, n - steps.back() - 1);
  if (!ladder.ok()) {
    r->Text("Subsampling failed: " + ladder.status().ToString());
    return Status::Ok();
  }
  r->Text("Histogram of c = N S / K (eq. 9, alpha = 1.0) over the points still present after " +
          step_note + ", 40 bins on log10 c over the range of all three. Costs recomputed from "
          "the definition; `max_matches_next_removal` checks that the largest cost is the one "
          "the subsampler removed next.");
  std::vector<std::vector<double>> all;
  Table summary{"fig3_cost_summary_" + m.name, "Cost distribution summary",
                {"removals", "points_left", "min_c", "median_c", "max_c", "next_removal_c",
                 "max_matches_next_removal"}, {}};
  for (uint32_t k : steps) {
    std::vector<uint8_t> alive(n, 1);
    for (uint32_t i = 0; i < k; ++i) alive[ladder->removal_order[i]] = 0;
    std::vector<double> costs = Costs(m, alive, ladder->sigma, ladder->epsilon);
    std::vector<double> sorted = costs;
    std::sort(sorted.begin(), sorted.end());
    const double next = k < ladder->removal_cost.size() ? ladder->removal_cost[k] : std::nan("");
    const bool match = std::fabs(sorted.back() - next) <= 1e-6 * std::fabs(next);
    summary.AddRow({std::to_string(k), std::to_string(costs.size()), FormatNumber(sorted.front(), 4),
                    FormatNumber(Median(sorted), 4), FormatNumber(sorted.back(), 4),
                    FormatNumber(next, 4), match ? "yes" : "NO"});
    all.push_back(std::move(costs));
  }
  double lo = 1e300, hi = -1e300;
  for (const auto& v : all)
    for (double x : v)
      if (x > 0) {
        lo = std::min(lo, std::log10(x));
        hi = std::max(hi, std::log10(x));
      }
  const int bins = 40;
  const double w = hi > lo ? (hi - lo) / bins : 1;
  Table hist{"fig3_cost_histogram_" + m.name, "", {"log10_c_bin_center"}, {}};
  for (uint32_t k : steps) hist.columns.push_back("count_after_" + std::to_string(k));
  std::vector<std::vector<double>> counts(all.size(), std::vector<double>(bins, 0));
  for (size_t s = 0; s < all.size(); ++s)
    for (double x : all[s]) {
      if (!(x > 0)) continue;
      const int b = std::min(bins - 1, int((std::log10(x) - lo) / w));
      counts[s][size_t(b)] += 1;
    }
  SvgPlot plot({"Figure 3 (" + m.name + "): histogram of cost c", "log10 c", "points", false,
                false});
  for (size_t s = 0; s < all.size(); ++s) {
    PlotSeries ps{"after " + std::to_string(steps[s]) + " removals", {}, {}};
    for (int b = 0; b < bins; ++b) {
      ps.x.push_back(lo + (b + 0.5) * w);
      ps.y.push_back(counts[s][size_t(b)]);
    }
    plot.Add(std::move(ps));
  }
  for (int b = 0; b < bins; ++b) {
    std::vector<std::string> row{FormatNumber(lo + (b + 0.5) * w, 3)};
    for (size_t s = 0; s < all.size(); ++s) row.push_back(FormatNumber(counts[s][size_t(b)], 0));
    hist.AddRow(row);
  }
  CSRBF_RETURN_IF_ERROR(r->AddTable(summary));
  CSRBF_RETURN_IF_ERROR(r->AddPlot("fig3_cost_" + m.name, plot));
  // The full histogram goes to CSV only: 40 rows would drown the report.
  CSRBF_RETURN_IF_ERROR(WriteTextFile(r->Path(hist.id + ".csv"), hist.ToCsv()));
  r->Text("Histogram data: [" + hist.id + ".csv](" + hist.id + ".csv)");
  (void)c;
  return Status::Ok();
}

}  // namespace csrbf::bench
