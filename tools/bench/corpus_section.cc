// The `corpus` section (issue 15, item 2): every corpus model at three
// sizes, our defaults against uniform random subsets and quadric
// decimation fitted the same way, with every quality figure, the topology of
// the extracted surface, bytes and times.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/bench/bench_model.h"
#include "tools/bench/corpus_results.h"

namespace csrbf::bench {
namespace {

const std::vector<std::string> kColumns = {
    "method", "size", "points", "bytes", "bits_per_point", "paper_psnr_db", "fwd_rms_psnr_db",
    "fwd_mean_psnr_db", "rev_rms_psnr_db", "sym_psnr_db", "hausdorff_pct", "fwd_unreachable",
    "components", "boundary_edges", "nonmanifold_edges", "sigma_pct", "encode_cpu_s",
    "decode_cpu_ms", "metric_cpu_s"};

std::vector<std::string> Cells(const MeasuredSurface& m, double peak) {
  const std::string method = m.setting == "defaults" ? m.method : m.method + " (" + m.setting + ")";
  if (!m.ok) return {method, m.size, std::to_string(m.asked), "failed: " + m.error};
  const ExactErrorReport& e = m.quality.exact;
  const MeshTopology& t = m.quality.topology;
  return {method,
          m.size,
          std::to_string(m.points),
          std::to_string(m.bytes),
          FormatNumber(8.0 * double(m.bytes) / std::max<uint32_t>(m.points, 1), 2),
          Db(m.quality.paper_psnr_db),
          Db(e.forward.rms_psnr_db),
          Db(e.forward.psnr_db),
          Db(e.reverse.rms_psnr_db),
          Db(e.symmetric_psnr_db),
          Percent(100 * e.hausdorff / peak),
          std::to_string(e.forward_unreachable),
          std::to_string(t.components),
          std::to_string(t.boundary_edges),
          std::to_string(t.nonmanifold_edges),
          Percent(100 * m.sigma / peak),
          FormatNumber(m.encode_cpu_s, 2),
          FormatNumber(1000 * m.quality.decode_cpu_s, 1),
          FormatNumber(m.quality.metric_cpu_s, 1)};
}

const MeasuredSurface* Find(const ModelResults& r, const std::string& method, uint32_t asked) {
  for (const MeasuredSurface& m : r.corpus)
    if (m.method == method && m.asked == asked) return &m;
  return nullptr;
}

// "exact (paper's)" for the summary, "" when not measured.
std::string Pair(const MeasuredSurface* m) {
  if (!m || !m->ok) return m ? "failed" : "";
  return Db(m->quality.exact.forward.rms_psnr_db) + " (" + Db(m->quality.paper_psnr_db) + ")";
}

std::string Signed(double d) {
  if (!std::isfinite(d)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f", d);
  return text;
}

std::string Diff(const MeasuredSurface* a, const MeasuredSurface* b) {
  if (!a || !b || !a->ok || !b->ok) return "";
  return Signed(a->quality.exact.forward.rms_psnr_db - b->quality.exact.forward.rms_psnr_db);
}

// "V12 N4, lossy-adaptive 14-bit (16 interpolating), fit automatic": the
// encoder's default coding.
std::string DefaultsLabel() {
  const CodingSetting d;
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "V" + std::string.
  std::string label = "V";
  label += std::to_string(d.position_bits);
  label += " N" + std::to_string(d.normal_bits);
  label += ", lossy-adaptive ";
  label += d.coefficient_bits == kCoefficientBitsByFit
               ? std::string("14-bit (16 interpolating)")
               : std::to_string(d.coefficient_bits) + "-bit";
  label += ", fit ";
  label += FitMethodName(d.fit);
  return label;
}

// The uniform random subsets measured at one size (every seed): the median
// of each figure, and the range of the exact forward one.
struct RandomFigures {
  size_t seeds = 0;
  double forward = std::nan(""), paper = std::nan("");
  double forward_min = std::nan(""), forward_max = std::nan("");
};

RandomFigures RandomAt(const ModelResults& r, uint32_t asked) {
  std::vector<double> forward, paper;
  for (const MeasuredSurface& m : r.corpus) {
    if (m.method != "uniform random" || m.asked != asked || !m.ok) continue;
    forward.push_back(m.quality.exact.forward.rms_psnr_db);
    paper.push_back(m.quality.paper_psnr_db);
  }
  RandomFigures f;
  f.seeds = forward.size();
  if (forward.empty()) return f;
  f.forward = Median(forward);
  f.paper = Median(paper);
  f.forward_min = *std::min_element(forward.begin(), forward.end());
  f.forward_max = *std::max_element(forward.begin(), forward.end());
  return f;
}

}  // namespace

Status WriteCorpusSection(const std::vector<ModelResults>& results, Report* r) {
  r->BeginSection("corpus", "Corpus: our defaults against random subsets and quadric decimation");
  const int res = results.empty() ? 0 : results.front().mesh_resolution;
  const uint64_t samples = results.empty() ? 0 : results.front().reverse_samples;
  r->Text(
      "Every model at three sizes (2,000 / 5,000 / 10,000 points, or 10% / 25% / 50% of a model "
      "under 20,000 points). **ours**: the encoder's defaults as `csrbf-enc --points N` runs them "
      "(automatic alpha, kept points smoothed onto the MPU surface, " +
      DefaultsLabel() +
      " coefficients). **uniform random**: random subsets of the same size (seeds 1 to N, "
      "`--random-seeds N`) through the same fitting stage with the same smoothing (the encoder "
      "has no option for a given subset, so the bench calls its staged internal API, "
      "codec/encode/pipeline.h); one draw is a noisy baseline on a small model, so the summary "
      "gives the median of each figure over the seeds, the range of the exact forward one, and "
      "compares ours with the medians. "
      "**quadric decimation**: VTK's vtkQuadricDecimation of the input mesh to the same vertex "
      "count (the model centered on its bounding box, as VTK keeps float32 points), its vertices "
      "fitted the same way, normals from the decimated mesh.");
  r->Text(
      "Figures: the paper's PSNR (eq. 5, Taubin distance at every input point) beside the exact "
      "ones of csrbf/exact_error.h. fwd: every input point to the decoded zero set (PSNR from "
      "the RMS distance, the headline, and from the mean, the paper's form); rev: " +
      std::to_string(samples) +
      " area-uniform samples of the decoded surface to the input's faces (to its points and "
      "normals when it has none); sym: the worse RMS of the two; Hausdorff: the larger maximum, "
      "in % of the bounding-box diagonal (the PSNR peak). Topology: the mesh csrbf-dec --mesh "
      "extracts at resolution " +
      std::to_string(res) +
      " (components; boundary edges, where the surface is open or the support ends). sigma in % "
      "of the diagonal. Times are CPU seconds of this process (encode: the whole pipeline, "
      "curvature included, 2-thread fit; decode: DecodeFile + MakeImplicit, best of 3; the "
      "machine was shared, so wall times would be inflated).");
  Table summary{"corpus_summary",
                "Exact forward PSNR from the RMS [dB] (the paper's PSNR in brackets) per model and size",
                {"model", "points", "size", "ours", "uniform random (median)", "random range",
                 "quadric decimation", "ours - random", "ours - random (paper)", "ours - decimation",
                 "ours rev_rms", "ours components", "ours boundary_edges", "ours bytes"},
                {}};
  for (const ModelResults& m : results) {
    if (!m.error.empty()) {
      summary.AddRow({m.entry.name, "", "", "failed: " + m.error});
      continue;
    }
    for (const CorpusSize& s : m.sizes) {
      const MeasuredSurface* ours = Find(m, "ours", s.points);
      const RandomFigures rnd = RandomAt(m, s.points);
      const MeasuredSurface* dec = Find(m, "quadric decimation", s.points);
      const bool ok = ours && ours->ok;
      const bool both = ok && rnd.seeds > 0;
      summary.AddRow({m.entry.name, std::to_string(m.points), s.label, Pair(ours),
                      rnd.seeds ? Db(rnd.forward) + " (" + Db(rnd.paper) + ")" : "",
                      rnd.seeds ? Db(rnd.forward_min) + " to " + Db(rnd.forward_max) + ", " +
                                      std::to_string(rnd.seeds) + " seeds"
                                : "",
                      dec && !dec->ok ? "n/a" : Pair(dec),
                      both ? Signed(ours->quality.exact.forward.rms_psnr_db - rnd.forward) : "",
                      both ? Signed(ours->quality.paper_psnr_db - rnd.paper) : "",
                      Diff(ours, dec),
                      ok ? Db(ours->quality.exact.reverse.rms_psnr_db) : "",
                      ok ? std::to_string(ours->quality.topology.components) : "",
                      ok ? std::to_string(ours->quality.topology.boundary_edges) : "",
                      ok ? std::to_string(ours->bytes) : ""});
    }
  }
  CSRBF_RETURN_IF_ERROR(r->AddTable(summary));
  for (const ModelResults& m : results) {
    if (!m.error.empty()) continue;
    r->Text("### " + m.entry.name + "\n\n" + m.entry.traits + "; " + std::to_string(m.points) +
            " points, " + std::to_string(m.triangles) + " triangles (`" + m.entry.source + "`).");
    Table t{"corpus_" + m.entry.name, "", kColumns, {}};
    for (const MeasuredSurface& s : m.corpus) t.AddRow(Cells(s, m.peak));
    CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  }
  return Status::Ok();
}

}  // namespace csrbf::bench
