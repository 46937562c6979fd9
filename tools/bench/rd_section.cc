// The `rd` section (issue 17): per model, our rate-distortion curve (the
// defaults at several point counts and the other coding settings the
// encoder's options reach today) against the Draco-mesh frontier (quadric
// decimations and the full mesh through draco_encoder -cl 10), all on the
// exact forward PSNR from the RMS distance; the equal-PSNR ratio table and
// one plot per model.
#include <cmath>

#include "tools/bench/corpus_results.h"
#include "tools/bench/frontier.h"

namespace csrbf::bench {
namespace {

double Psnr(const MeasuredSurface& m) { return m.quality.exact.forward.rms_psnr_db; }

std::vector<RatePoint> Points(const std::vector<const std::vector<MeasuredSurface>*>& sets) {
  std::vector<RatePoint> out;
  for (const auto* set : sets)
    for (const MeasuredSurface& m : *set)
      if (m.ok) out.push_back({Psnr(m), double(m.bytes)});
  return out;
}

PlotSeries Series(const std::string& name, const std::vector<MeasuredSurface>& rows, bool line,
                  bool paper = false) {
  PlotSeries s{name, {}, {}, line};
  for (const MeasuredSurface& m : rows) {
    if (!m.ok) continue;
    s.x.push_back(double(m.bytes));
    s.y.push_back(paper ? m.quality.paper_psnr_db : Psnr(m));
  }
  return s;
}

void AddRows(Table* t, const std::string& series, const std::vector<MeasuredSurface>& rows) {
  for (const MeasuredSurface& m : rows) {
    if (!m.ok) {
      t->AddRow({series, m.setting, m.size, std::to_string(m.asked), "failed: " + m.error});
      continue;
    }
    const ExactErrorReport& e = m.quality.exact;
    t->AddRow({series, m.setting, m.size, std::to_string(m.points), std::to_string(m.bytes),
               Db(e.forward.rms_psnr_db), Db(m.quality.paper_psnr_db), Db(e.forward.psnr_db),
               Db(e.reverse.rms_psnr_db), std::to_string(m.quality.topology.components),
               std::to_string(m.quality.topology.boundary_edges), FormatNumber(m.encode_cpu_s, 2),
               FormatNumber(1000 * m.quality.decode_cpu_s, 1)});
  }
}

// The Draco bytes and our ratio at `psnr` on `front` ("" cells when empty).
std::pair<std::string, std::string> Ratio(const std::vector<RatePoint>& front, double psnr,
                                          double ours_bytes) {
  const FrontierBytes f = BytesAt(front, psnr);
  switch (f.where) {
    case FrontierBytes::Where::kInside:
      return {FormatNumber(f.bytes, 0), FormatNumber(ours_bytes / f.bytes, 2)};
    case FrontierBytes::Where::kBelow:
      return {"<= " + FormatNumber(f.bytes, 0), ">= " + FormatNumber(ours_bytes / f.bytes, 2)};
    case FrontierBytes::Where::kAbove:
      return {"frontier ends at " + Db(front.back().psnr_db) + " dB", ""};
    case FrontierBytes::Where::kEmpty: break;
  }
  return {"", ""};
}

}  // namespace

Status WriteRateSection(const std::vector<ModelResults>& results, Report* r) {
  r->BeginSection("rd", "Rate-distortion against the Draco-mesh frontier");
  r->Text(
      "What a user stores instead of a .csrbf: the input mesh decimated by VTK's "
      "vtkQuadricDecimation (one pass with target reduction 1 - target / vertices, to 1,000 / "
      "2,000 / 3,500 / 5,000 / 10,000 vertices, or 5% .. 50% of a model under 20,000 points) and compressed by "
      "`draco_encoder -cl 10 -qp 10/12/14` (positions and connectivity, no normals), and the "
      "full mesh at qp 8/10/12. Its quality is the exact forward error of the decoded Draco mesh "
      "(every input point to its triangles) with the same metric code and peak as ours. VTK and "
      "Draco get the model moved to its bounding-box center and their output is moved back (both "
      "keep float32 points: at 1e6 that would measure float32, not the coder). The "
      "frontier is the Pareto set of those points; its bytes at our PSNR are interpolated "
      "linearly in log bytes between neighbouring frontier points. Where our PSNR is below the "
      "frontier's lowest point the frontier's bytes there are at most that point's, so the "
      "ratio is a lower bound (>=). Ours: the defaults at the corpus sizes and 1,000 points (5% "
      "of a small model), and at the middle size other settings the options reach: C12 "
      "(--coef lossy-adaptive:12), V11 C12 (with --pos-bits 11) and the previous defaults, "
      "interpolate N8 C16 (--fit interpolate --normal-bits 8 --coef lossy-adaptive:16). Draco's point-cloud coder is in Figure 6 (bunny run: the same subsets plus the "
      "coefficients); the issue quotes no "
      "G-PCC figure, and G-PCC (TMC13) is not packaged for Debian 12. General-purpose "
      "compressors are not shown: a .csrbf through xz or zstd does not shrink (its streams are "
      "entropy-coded), and the coefficient baselines are in the coefficients section. Draco's "
      "times are process wall times (encode includes the decimation).");
  Table ratio{"rd_ratio",
              "Equal-PSNR ratio: our bytes / the Draco-mesh frontier's bytes at our exact forward PSNR (RMS)",
              {"model", "size", "ours_bytes", "ours_fwd_rms_psnr_db", "ours_paper_psnr_db",
               "draco_frontier_bytes", "ours_over_draco", "our_best_setting_bytes",
               "best_over_draco"},
              {}};
  const std::vector<std::string> cols = {"series", "setting", "size", "points", "bytes",
                                         "fwd_rms_psnr_db", "paper_psnr_db", "fwd_mean_psnr_db",
                                         "rev_rms_psnr_db", "components", "boundary_edges",
                                         "encode_s", "decode_ms"};
  struct PerModel {
    const ModelResults* m;
    Table table;
    SvgPlot plot;
  };
  std::vector<PerModel> per_model;
  for (const ModelResults& m : results) {
    if (!m.error.empty()) {
      ratio.AddRow({m.entry.name, "", "failed: " + m.error});
      continue;
    }
    const std::vector<RatePoint> draco = ParetoFrontier(Points({&m.draco}));
    const std::vector<RatePoint> best = ParetoFrontier(Points({&m.ours, &m.settings, &m.cheap}));
    for (const CorpusSize& s : m.sizes) {
      const MeasuredSurface* o = nullptr;
      for (const MeasuredSurface& x : m.ours)
        if (x.asked == s.points) o = &x;
      if (!o || !o->ok) {
        ratio.AddRow({m.entry.name, s.label, o ? "failed: " + o->error : "not measured"});
        continue;
      }
      const auto [db, dr] = Ratio(draco, Psnr(*o), double(o->bytes));
      const FrontierBytes b = BytesAt(best, Psnr(*o));
      const bool have_best = b.where == FrontierBytes::Where::kInside;
      const std::string bdr = have_best ? Ratio(draco, Psnr(*o), b.bytes).second : "";
      ratio.AddRow({m.entry.name, s.label, std::to_string(o->bytes), Db(Psnr(*o)),
                    Db(o->quality.paper_psnr_db), db, dr,
                    have_best ? FormatNumber(b.bytes, 0) : "", bdr});
    }
    Table t{"rd_" + m.entry.name, "", cols, {}};
    AddRows(&t, "ours", m.ours);
    AddRows(&t, "ours (settings)", m.settings);
    AddRows(&t, "ours " + CombinedCheapSetting().name, m.cheap);
    AddRows(&t, "Draco mesh", m.draco);
    SvgPlot plot({"Rate-distortion (" + m.entry.name + ")", "file size [bytes]",
                  "exact forward PSNR from the RMS [dB]", true, false});
    plot.Add(Series("ours, defaults", m.ours, true));
    plot.Add(Series("ours, defaults (paper's PSNR)", m.ours, true, true));
    plot.Add(Series("ours, " + CombinedCheapSetting().name, m.cheap, true));
    plot.Add(Series("ours, other settings", m.settings, false));
    for (int qp : {10, 12, 14}) {
      std::vector<MeasuredSurface> rows;
      for (const MeasuredSurface& d : m.draco)
        if (d.size != "full" && d.setting == "qp " + std::to_string(qp)) rows.push_back(d);
      if (!rows.empty()) plot.Add(Series("Draco, decimated, qp " + std::to_string(qp), rows, false));
    }
    std::vector<MeasuredSurface> full;
    for (const MeasuredSurface& d : m.draco)
      if (d.size == "full") full.push_back(d);
    if (!full.empty()) plot.Add(Series("Draco, full mesh, qp 8/10/12", full, false));
    PlotSeries f{"Draco-mesh frontier", {}, {}, true};
    for (const RatePoint& p : draco) {
      f.x.push_back(p.bytes);
      f.y.push_back(p.psnr_db);
    }
    plot.Add(std::move(f));
    per_model.push_back({&m, std::move(t), std::move(plot)});
  }
  CSRBF_RETURN_IF_ERROR(r->AddTable(ratio));
  for (PerModel& p : per_model) {
    r->Text("### " + p.m->entry.name + (p.m->draco_note.empty() ? "" : "\n\n" + p.m->draco_note));
    CSRBF_RETURN_IF_ERROR(r->AddPlot("rd_" + p.m->entry.name, p.plot));
    CSRBF_RETURN_IF_ERROR(r->AddTable(p.table));
  }
  return Status::Ok();
}

}  // namespace csrbf::bench
