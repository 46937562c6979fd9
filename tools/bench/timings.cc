// Timings (issue item 5) and the coefficient coders against general-purpose
// compressors (item 6). Every figure is a median over BenchConfig::repeats
// runs; the Draco and compressor baselines run in the same process run, on
// the same points and the same coefficient bytes.
#include <chrono>
#include <cmath>

#include "csrbf/coefficient_coder.h"
#include "csrbf/csrbf_fit.h"
#include "csrbf/curvature.h"
#include "csrbf/decoder.h"
#include "csrbf/offsurface.h"
#include "tools/bench/baselines.h"
#include "tools/bench/sections.h"

namespace csrbf::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Rate(double amount, double seconds, const char* unit) {
  if (!(seconds > 0)) return "";
  const double v = amount / seconds;
  if (v >= 1e6) return FormatNumber(v / 1e6, 2) + " M" + unit + "/s";
  if (v >= 1e3) return FormatNumber(v / 1e3, 1) + " k" + unit + "/s";
  return FormatNumber(v, 1) + " " + unit + "/s";
}

}  // namespace

Status RunTimings(const Model& m, const BenchConfig& c, Report* r) {
  const uint32_t n = uint32_t(m.positions.size());
  const uint32_t target = std::max<uint32_t>(32, uint32_t(std::lround(0.1 * n)));
  const int reps = std::max(1, c.repeats);
  r->BeginSection("timings_" + m.name, "Timings (" + m.name + ", to 10% = " +
                                           std::to_string(target) + " points)");
  Table t{"timings_" + m.name, "Median wall time over " + std::to_string(reps) + " runs",
          {"what", "seconds", "rate", "note"}, {}};
  // Curvature.
  std::vector<double> tc{m.t_curvature};
  for (int i = 1; i < reps; ++i) {
    const auto t0 = Clock::now();
    auto k = EstimateCurvatures(m.normalized, m.normals, MpuOptions());
    if (!k.ok()) break;
    tc.push_back(Since(t0));
  }
  t.AddRow({"curvature (MPU fit + evaluation)", FormatNumber(Median(tc), 3),
            Rate(n, Median(tc), "pt"), "input points per second"});
  // Subsampling.
  std::vector<double> ts;
  for (int i = 0; i < reps; ++i) {
    auto l = MakeLadder(m, 1.0, target);
    if (!l.ok()) return Status::Ok();
    ts.push_back(l->seconds);
  }
  const double removed = double(n - target);
  t.AddRow({"subsampling (eq. 9, alpha 1)", FormatNumber(Median(ts), 3),
            Rate(removed, Median(ts), "removal"),
            "paper: 4,100 removals/s, bunny to 10%, 1.3 GHz laptop"});
  // Whole encoder.
  std::vector<double> te, tfit, tgeom, tcoef;
  Bytes file;
  for (int i = 0; i < reps; ++i) {
    EncodeOptions o;
    o.target_points = target;
    o.measure_quality = false;
    EncodeReport rep;
    const auto t0 = Clock::now();
    auto out = Encode(m.positions, m.normals, o, &rep);
    const double s = Since(t0);
    if (!out.ok()) {
      r->Text("Encode failed: " + out.status().ToString());
      return r->AddTable(t);
    }
    file = std::move(*out);
    te.push_back(s);
    tfit.push_back(rep.t_fit);
    tgeom.push_back(rep.t_geometry);
    tcoef.push_back(rep.t_coefficients);
  }
  const double in_bytes = 24.0 * n;  // float32 x y z nx ny nz
  t.AddRow({"encode (whole pipeline)", FormatNumber(Median(te), 3),
            Rate(in_bytes, Median(te), "B") + ", " + Rate(n, Median(te), "pt"),
            "bytes of float32 input (24 B/point); curvature included"});
  t.AddRow({"encode: quantize + code geometry", FormatNumber(Median(tgeom), 4), "", ""});
  t.AddRow({"encode: fit (support, off-surface, solve)", FormatNumber(Median(tfit), 3), "", ""});
  t.AddRow({"encode: coefficient coding", FormatNumber(Median(tcoef), 4), "", ""});
  // The solve alone, on the file's own centers.
  auto d = DecodeFile(file);
  if (d.ok()) {
    auto targets = BuildTargets(d->header.point_count, d->header.delta, d->halvings);
    if (targets.ok()) {
      std::vector<double> tsolve;
      FitReport fr;
      for (int i = 0; i < reps; ++i) {
        FitOptions fo;
        fo.kernel = d->header.kernel;
        fo.sigma = d->header.sigma;
        auto lam = SolveCsrbf(d->centers, *targets, fo, &fr);
        if (!lam.ok()) break;
        tsolve.push_back(fr.seconds);
      }
      if (!tsolve.empty())
        t.AddRow({"solve (assembly + " + fr.solver + ")", FormatNumber(Median(tsolve), 3),
                  Rate(double(d->centers.size()), Median(tsolve), "center"),
                  std::to_string(d->centers.size()) + " centers, nnz " + std::to_string(fr.nnz) +
                      ", assembly " + FormatNumber(fr.assembly_seconds, 3) + " s, factor " +
                      FormatNumber(fr.factor_seconds, 3) + " s"});
    }
  }
  // Decoder.
  std::vector<double> td, tdi;
  uint32_t points = 0;
  for (int i = 0; i < std::max(reps, 5); ++i) {
    auto t0 = Clock::now();
    auto dd = DecodeFile(file);
    const double s = Since(t0);
    if (!dd.ok()) break;
    auto f = dd->MakeImplicit();
    const double s2 = Since(t0);
    if (!f.ok()) break;
    points = dd->header.point_count;
    td.push_back(s);
    tdi.push_back(s2);
  }
  if (!td.empty()) {
    t.AddRow({"decode (DecodeFile)", FormatNumber(Median(td), 4),
              Rate(double(file.size()), Median(td), "B") + ", " + Rate(points, Median(td), "pt"),
              std::to_string(file.size()) + " B file"});
    t.AddRow({"decode + MakeImplicit", FormatNumber(Median(tdi), 4), Rate(points, Median(tdi), "pt"),
              "ready to evaluate f"});
  }
  // Draco on the same kept points, and on the whole input.
  std::string draco_note;
  {
    auto l = MakeLadder(m, 1.0, target);
    std::vector<Vec3> p, nn;
    if (l.ok())
      for (uint32_t i : l->kept) {
        p.push_back(m.positions[i]);
        nn.push_back(m.normals[i]);
      }
    for (int pass = 0; pass < 2; ++pass) {
      const bool full = pass == 1;
      auto dr = DracoRoundTrip(c.work_dir, "timing_" + m.name, full ? std::span<const Vec3>(m.positions) : p,
                               full ? std::span<const Vec3>(m.normals) : nn, 12, 8, reps);
      if (!dr.ok()) {
        draco_note = "Draco not measured: " + dr.status().ToString();
        break;
      }
      const double pts = full ? n : double(p.size());
      const std::string what = full ? "all input points" : "the same kept points";
      t.AddRow({"draco_encoder -qp 12 -qn 8 -cl 10, " + what, FormatNumber(dr->encode_seconds, 3),
                Rate(24.0 * pts, dr->encode_seconds, "B") + ", " + Rate(pts, dr->encode_seconds, "pt"),
                std::to_string(dr->bytes) + " B .drc; process wall time incl. PLY read"});
      t.AddRow({"draco_decoder, " + what, FormatNumber(dr->decode_seconds, 3),
                Rate(double(dr->bytes), dr->decode_seconds, "B") + ", " +
                    Rate(pts, dr->decode_seconds, "pt"),
                "process wall time incl. PLY write"});
    }
  }
  r->Text("Machine: see the top of this report. Rates in MB/s count 24 bytes per input point "
          "(float32 position and normal) for encoders and the compressed file for decoders. "
          "Draco runs as a subprocess, so its times include process start and PLY file I/O "
          "(a few ms); ours are in-process. Draco only stores points: our encoder also "
          "estimates curvature, subsamples and solves the CSRBF, so its encode rate is not "
          "a like-for-like race. " + draco_note);
  return r->AddTable(t);
}

Status RunCoefficientCoders(const Model& m, const BenchConfig& c, Report* r) {
  const uint32_t n = uint32_t(m.positions.size());
  const uint32_t target = std::max<uint32_t>(32, uint32_t(std::lround(0.1 * n)));
  r->BeginSection("coefficients_" + m.name,
                  "Coefficient coders against general-purpose compressors (" + m.name + ")");
  EncodeOptions o;
  o.target_points = target;
  o.measure_quality = false;
  // Lossless, so that the array is the fit's float32 output, not values
  // already quantized by a lossy mode (which every coder would find easy).
  o.coefficients = {CoefficientMode::kLosslessPpm, 0, 1};
  auto out = Encode(m.positions, m.normals, o, nullptr);
  if (!out.ok()) {
    r->Text("Encode failed: " + out.status().ToString());
    return Status::Ok();
  }
  auto d = DecodeFile(*out);
  if (!d.ok()) {
    r->Text("Decode failed: " + d.status().ToString());
    return Status::Ok();
  }
  const std::vector<float>& lambda = d->coefficients;
  const double count = double(lambda.size());
  Table t{"coefficients_" + m.name,
          std::to_string(lambda.size()) + " float32 coefficients (the fit of " +
              std::to_string(d->header.point_count) + " points)",
          {"coder", "bytes", "bits_per_coefficient", "lossless"}, {}};
  t.AddRow({"raw float32", std::to_string(4 * lambda.size()), "32.00", "yes"});
  struct Ours {
    const char* name;
    CoefficientCoding coding;
    bool lossless;
  };
  const Ours ours[] = {
      {"ours: lossless PPM k=0 (predicted, 16 iterations)", {CoefficientMode::kLosslessPpm, 0, 0}, true},
      {"ours: lossless PPM k=1 (predicted, 16 iterations)", {CoefficientMode::kLosslessPpm, 0, 1}, true},
      {"ours: lossless PPM k=1, no prediction", {CoefficientMode::kLosslessPpm, 0, 1, 0}, true},
      {"ours: byte shuffle + zstd", {CoefficientMode::kLosslessZstd, 0, 0}, true},
      {"ours: lossy uniform 12 bits (paper)", {CoefficientMode::kLossyUniform, 12, 0}, false},
      {"ours: lossy adaptive 12 bits", {CoefficientMode::kLossyAdaptive, 12, 0}, false},
      {"ours: lossy adaptive 16 bits (the interpolating fit's default)", {CoefficientMode::kLossyAdaptive, 16, 0}, false},
      {"ours: predicted, 16 iterations (no values stored, spec §10.13)",
       {CoefficientMode::kPredicted, 0, 0}, false},
  };
  CSRBF_ASSIGN_OR_RETURN(std::vector<double> targets,
                         BuildTargets(d->positions.size(), d->header.delta, d->halvings));
  for (const Ours& k : ours) {
    auto bytes = EncodeCoefficients(
        k.coding, lambda, CoefficientGeometry(d->centers, targets, d->header.kernel, d->header.sigma),
        nullptr);
    if (!bytes.ok()) {
      t.AddRow({k.name, "failed: " + bytes.status().ToString()});
      continue;
    }
    t.AddRow({k.name, std::to_string(bytes->size()), FormatNumber(8.0 * bytes->size() / count, 2),
              k.lossless ? "yes" : "no"});
  }
  const std::string raw = c.work_dir + "/coef_" + m.name + ".f32";
  CSRBF_RETURN_IF_ERROR(WriteFloats(raw, lambda));
  std::string missing;
  for (Compressor k : {Compressor::kZstd19, Compressor::kXz9e, Compressor::kPpmd7z}) {
    auto size = CompressedSize(k, raw);
    if (!size.ok()) {
      missing += std::string(CompressorName(k)) + ": " + size.status().ToString() + ". ";
      continue;
    }
    t.AddRow({CompressorName(k), std::to_string(*size), FormatNumber(8.0 * double(*size) / count, 2),
              "yes"});
  }
  if (auto size = FpzipBestSize(c.work_dir, lambda); size.ok()) {
    t.AddRow({"fpzip (best of three layouts)", std::to_string(*size),
              FormatNumber(8.0 * double(*size) / count, 2), "yes"});
  } else {
    missing += "fpzip: " + size.status().ToString() + ". ";
  }
  r->Text("The same float32 coefficient array (COEF order, spec §10.1) given to every coder. "
          "Our sizes are the COEF payloads (padding included); zstd and xz sizes are their "
          "files (a few header bytes); the 7z archive includes its headers (about 100-150 "
          "bytes); fpzip's is the smallest of its 1D and two 2D layouts of the same values "
          "(its predictor follows the layout). " + missing);
  return r->AddTable(t);
}

}  // namespace csrbf::bench
