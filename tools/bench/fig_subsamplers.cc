// Paper Figure 4: PSNR against point count for our subsampling (alpha = 1.0,
// 1.5, 2.5; beta = 1.5 for all), a uniform random subset, and the four VTK
// mesh decimations, every point set fitted by the same CSRBF fitter
// (EncodeKept: C2, V = 12, N = 8, default coefficient coding). The curve's
// counts are fractions of the input plus exactly 2,000 / 5,000 / 10,000 (the
// issue's table). Our subsets get the library's default smoothing of the kept
// points (EncodeOptions::smooth_centers / smooth_normals, onto the MPU surface
// of the whole input); one row shows the default without it.
#include <algorithm>
#include <chrono>
#include <memory>

#include "codec/encode/pipeline.h"
#include "csrbf/ply.h"
#include "tools/bench/mesh_decimate.h"
#include "tools/bench/sections.h"

namespace csrbf::bench {
namespace {

void AddRow(Table* t, PlotSeries* s, const std::string& method, uint32_t asked,
            const EncodeRow& row, double extra_seconds) {
  if (!row.ok) {
    t->AddRow({method, std::to_string(asked), "", "failed: " + row.error});
    return;
  }
  const EncodeReport& e = row.report;
  t->AddRow({method, std::to_string(asked), std::to_string(e.points), FormatNumber(e.psnr_db, 2),
             FormatNumber(e.psnr_between_centers_db, 2), std::to_string(e.holes),
             std::to_string(e.file_bytes), FormatNumber(extra_seconds, 3)});
  s->x.push_back(e.points);
  s->y.push_back(e.psnr_db);
}

// What the encoder's PrepareSelection builds (the MPU surface included, for
// smoothing the kept points), from the model's own normalized points.
Result<encode_internal::Selection> ModelSelection(const Model& m) {
  encode_internal::Selection sel{m.transform, m.normalized, m.max_abs_curvature};
  CSRBF_ASSIGN_OR_RETURN(MpuImplicit mpu, MpuImplicit::Build(m.normalized, m.normals, MpuOptions()));
  sel.surface = std::make_shared<const MpuImplicit>(std::move(mpu));
  return sel;
}

}  // namespace

Status RunSubsamplers(const Model& m, const std::string& mesh_path, const BenchConfig& c,
                      Report* r) {
  std::vector<uint32_t> counts = CurveCounts(m, c);
  if (!counts.empty()) {
    for (uint32_t k : {2000u, 5000u, 10000u})
      if (k < m.positions.size() && !c.quick) counts.push_back(k);
    std::sort(counts.begin(), counts.end());
    counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  }
  r->BeginSection("fig4_subsamplers_" + m.name,
                  "Figure 4: our subsampling against random and mesh decimation (" + m.name + ")");
  if (counts.empty()) {
    r->Text("Model too small for this figure.");
    return Status::Ok();
  }
  Table t{"fig4_subsamplers_" + m.name, "PSNR [dB] per point-selection method",
          {"method", "target_points", "points", "psnr_db", "psnr_between_centers_db", "holes",
           "file_bytes", "selection_s"}, {}};
  SvgPlot plot({"Figure 4 (" + m.name + "): PSNR vs points", "points", "PSNR [dB]", false, false});
  const EncodeOptions o;  // the library defaults: C2, beta 1.5, V12 N8, default coefficients
  auto selection = ModelSelection(m);
  if (!selection.ok()) return selection.status();
  const encode_internal::Selection& sel = *selection;
  for (double alpha : {1.0, 1.5, 2.5}) {
    const std::string name = "ours, alpha = " + FormatNumber(alpha, 1);
    PlotSeries s{name, {}, {}};
    auto ladder = MakeLadder(m, alpha, counts.front());
    if (!ladder.ok()) {
      t.AddRow({name, "", "", "failed: " + ladder.status().ToString()});
      continue;
    }
    for (uint32_t count : counts)
      AddRow(&t, &s, name, count, EncodeSubset(m, KeptAt(*ladder, count), o, &sel), ladder->seconds);
    plot.Add(std::move(s));
  }
  {
    // The library's default: alpha chosen from each target by the subsampler
    // (SubsampleOptions::alpha = 0), as csrbf-enc --points does; then the
    // same subsets without the smoothing of the kept points.
    const std::string name = "ours, automatic alpha (default)";
    const std::string raw_name = "ours, automatic alpha, unsmoothed";
    PlotSeries s{name, {}, {}}, s_raw{raw_name, {}, {}};
    EncodeOptions raw = o;
    raw.smooth_centers = raw.smooth_normals = false;
    for (uint32_t count : counts) {
      EncodeReport rep;
      auto t0 = std::chrono::steady_clock::now();
      auto kept = encode_internal::SelectPoints(sel, o, count, &rep);
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!kept.ok()) {
        t.AddRow({name, std::to_string(count), "", "failed: " + kept.status().ToString()});
        continue;
      }
      AddRow(&t, &s, name, count, EncodeSubset(m, *kept, o, &sel), secs);
      AddRow(&t, &s_raw, raw_name, count, EncodeSubset(m, *kept, raw, &sel), secs);
    }
    plot.Add(std::move(s));
    plot.Add(std::move(s_raw));
  }
  {
    PlotSeries s{"uniform random", {}, {}};
    for (uint32_t count : counts)
      AddRow(&t, &s, "uniform random", count,
             EncodeSubset(m, RandomSubset(uint32_t(m.positions.size()), count, 1), o), 0);
    plot.Add(std::move(s));
  }
  std::string vtk_note;
  if (!DecimatorsAvailable()) {
    vtk_note = "**The VTK decimations are missing from this run: csrbf-bench was built without "
               "VTK (libvtk9-dev not found at configure time).**";
  } else if (mesh_path.empty()) {
    vtk_note = "No mesh for this model (generated point set), so no VTK decimations.";
  } else {
    PlyReadOptions ro;
    ro.keep_triangles = true;
    ro.keep_extra_properties = false;
    auto mesh = ReadPlyFile(mesh_path, ro);
    if (!mesh.ok() || mesh->triangles.empty() || mesh->positions.size() != m.positions.size()) {
      vtk_note = "The input has no faces (or could not be re-read), so no VTK decimations.";
    } else {
      vtk_note = "VTK decimations: fitted on the decimated vertices themselves (as the paper did), "
                 "normals from the decimated mesh oriented like the nearest input normal; "
                 "selection_s is the VTK filter time (all adjustment passes).";
      for (Decimator d : kAllDecimators) {
        PlotSeries s{DecimatorName(d), {}, {}};
        for (uint32_t count : counts) {
          auto dec = Decimate(d, m.positions, mesh->triangles, m.normals, count);
          if (!dec.ok()) {
            t.AddRow({DecimatorName(d), std::to_string(count), "", "failed: " + dec.status().ToString()});
            continue;
          }
          AddRow(&t, &s, DecimatorName(d), count,
                 EncodeForeign(m, dec->positions, dec->normals, o), dec->seconds);
        }
        plot.Add(std::move(s));
      }
    }
  }
  r->Text("Every point set is fitted by the same fitter (Wendland C2, beta = 1.5, V = 12, N = 8, "
          "default coefficient coding: lossy-adaptive, 16 bits); PSNR (eq. 5) over all input points. For the subset methods "
          "the between-centers PSNR leaves out the kept points (input points that became centers; "
          "without smoothing they are interpolated exactly, a free advantage a decimated mesh's new "
          "vertices do not get). Our rows use the library default: each kept point is moved onto the "
          "MPU implicit of the whole input and takes its normal from it (EncodeOptions::smooth_centers, "
          "smooth_normals; only while at most 30% of the input is kept, smooth_max_kept_fraction); "
          "\"unsmoothed\" is the same subset without that step. " + vtk_note);
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  return r->AddPlot("fig4_subsamplers_" + m.name, plot);
}

}  // namespace csrbf::bench
