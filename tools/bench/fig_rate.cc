// Paper Figure 6: rate-distortion, file size against PSNR. Our coder over
// point counts and over position / normal bit depths, the paper's lossy
// coefficient scheme (12 bits), and the real-world alternative: Draco
// point-cloud compression of the same subsampled points plus the CSRBF
// coefficients (fitted on Draco's decoded points) compressed with zstd -19.
#include "csrbf/decoder.h"
#include "tools/bench/baselines.h"
#include "tools/bench/sections.h"

namespace csrbf::bench {

Status RunRateDistortion(const Model& m, const BenchConfig& c, Report* r) {
  const std::vector<uint32_t> counts = CurveCounts(m, c);
  r->BeginSection("fig6_rate_" + m.name, "Figure 6: rate-distortion (" + m.name + ")");
  const std::optional<Ladder> ladder = CurveLadder(m, counts, r);
  if (!ladder) return Status::Ok();
  Table t{"fig6_rate_" + m.name, "File size against PSNR",
          {"scheme", "points", "V", "N", "coefficients", "file_bytes", "bits_per_point",
           "psnr_db", "psnr_between_centers_db"}, {}};
  SvgPlot plot({"Figure 6 (" + m.name + "): rate-distortion", "file size [bytes]", "PSNR [dB]",
                true, false});
  auto add = [&](PlotSeries* s, const std::string& scheme, int v, int n, const std::string& coef,
                 uint64_t bytes, const EncodeReport& e) {
    t.AddRow({scheme, std::to_string(e.points), std::to_string(v), std::to_string(n), coef,
              std::to_string(bytes), FormatNumber(8.0 * double(bytes) / e.points, 2),
              FormatNumber(e.psnr_db, 2), FormatNumber(e.psnr_between_centers_db, 2)});
    s->x.push_back(double(bytes));
    s->y.push_back(e.psnr_db);
  };
  auto ours = [&](PlotSeries* s, const std::string& scheme, uint32_t count, int v, int n,
                  CoefficientCoding coding, const std::string& coef) {
    EncodeOptions o;
    o.position_bits = v;
    o.normal_bits = n;
    o.coefficients = coding;
    EncodeRow row = EncodeSubset(m, KeptAt(*ladder, count), o);
    if (!row.ok) {
      t.AddRow({scheme, std::to_string(count), std::to_string(v), std::to_string(n), coef,
                "failed: " + row.error});
      return;
    }
    add(s, scheme, v, n, coef, row.file.size(), row.report);
  };
  // The library default is lossy-adaptive (README, "Coefficients: why the
  // default is lossy"); lossless PPM is the paper's choice. Both are plotted.
  const CoefficientCoding deflt = EncodeOptions().coefficients;
  const CoefficientCoding lossless{CoefficientMode::kLosslessPpm, 0, 1};
  const CoefficientCoding lossy{CoefficientMode::kLossyUniform, 12, 0};
  const std::string deflt_name = "default (" + std::string(CoefficientModeName(deflt.mode)) + ", " +
                                 (deflt.bits == kCoefficientBitsByFit
                                      ? std::string("B by the fit")
                                      : std::to_string(deflt.bits) + " bits") +
                                 ")";
  {
    PlotSeries s{"ours V12 N8, " + deflt_name, {}, {}};
    for (uint32_t k : counts) ours(&s, s.name, k, 12, 8, deflt, deflt_name);
    plot.Add(std::move(s));
  }
  {
    PlotSeries s{"ours V12 N8, lossless PPM", {}, {}};
    for (uint32_t k : counts) ours(&s, s.name, k, 12, 8, lossless, "lossless PPM k=1");
    plot.Add(std::move(s));
  }
  {
    PlotSeries s{"ours V12 N8, lossy 12-bit (paper)", {}, {}};
    for (uint32_t k : counts) ours(&s, s.name, k, 12, 8, lossy, "lossy uniform 12 bits");
    plot.Add(std::move(s));
  }
  const uint32_t mid = counts[counts.size() / 2];
  const std::vector<int> vs = c.quick ? std::vector<int>{8, 11, 14} : std::vector<int>{8, 9, 10, 11, 12, 13, 14};
  const std::vector<int> ns = c.quick ? std::vector<int>{4, 7, 10} : std::vector<int>{4, 5, 6, 7, 8, 9, 10};
  {
    PlotSeries s{"ours V 8..14 (N8), " + std::to_string(mid) + " pts", {}, {}};
    for (int v : vs) ours(&s, "ours V sweep", mid, v, 8, deflt, deflt_name);
    plot.Add(std::move(s));
  }
  {
    PlotSeries s{"ours N 4..10 (V12), " + std::to_string(mid) + " pts", {}, {}};
    for (int n : ns) ours(&s, "ours N sweep", mid, 12, n, deflt, deflt_name);
    plot.Add(std::move(s));
  }
  std::string draco_note;
  {
    PlotSeries s{"Draco qp12 qn8 + zstd -19 coefs", {}, {}};
    for (uint32_t k : counts) {
      const std::vector<uint32_t> kept = KeptAt(*ladder, k);
      std::vector<Vec3> p, n;
      for (uint32_t i : kept) {
        p.push_back(m.positions[i]);
        n.push_back(m.normals[i]);
      }
      auto dr = DracoRoundTrip(c.work_dir, "rd_" + m.name, p, n, 12, 8, 1);
      if (!dr.ok()) {
        draco_note = "Draco baseline not measured: " + dr.status().ToString();
        break;
      }
      EncodeOptions o;
      o.position_bits = 16;  // re-quantizing Draco's 12-bit grid costs nothing measurable
      // Lossless, so the zstd input is the fit's real float32 coefficients.
      o.coefficients = lossless;
      EncodeRow row = EncodeForeign(m, dr->positions, dr->normals, o);
      if (!row.ok) {
        t.AddRow({"draco+zstd", std::to_string(k), "12", "8", "zstd -19", "failed: " + row.error});
        continue;
      }
      auto d = DecodeFile(row.file);
      if (!d.ok()) continue;
      const std::string raw = c.work_dir + "/rd_coef_" + m.name + ".f32";
      CSRBF_RETURN_IF_ERROR(WriteFloats(raw, d->coefficients));
      auto z = CompressedSize(Compressor::kZstd19, raw);
      if (!z.ok()) {
        draco_note = "Draco baseline not measured: " + z.status().ToString();
        break;
      }
      add(&s, "draco+zstd", 12, 8, "float32 + zstd -19", dr->bytes + *z, row.report);
    }
    plot.Add(std::move(s));
  }
  r->Text("Our files are complete .csrbf files (header, positions, normals, off-surface "
          "halvings, coefficients, CRCs). The Draco alternative is the .drc of the same "
          "subsampled points (quantization 12 bits positions, 8 bits normals, -cl 10) plus the "
          "2N float32 coefficients of a CSRBF fitted on Draco's decoded points, compressed with "
          "zstd -19; it omits sigma, delta and the kernel (a few bytes), so it is slightly "
          "flattered. PSNR (eq. 5) over all input points; the between-centers figure is not "
          "defined for the Draco points (they are not input points). " + draco_note);
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  return r->AddPlot("fig6_rate_" + m.name, plot);
}

}  // namespace csrbf::bench
