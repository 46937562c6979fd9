// Predicted coefficients (issue 17; spec §10.13): what a file costs and how
// good its surface is when the decoder computes lambda itself, against the
// stored default (mode 3, B = 16), per model and point count. Each (model,
// count) selects its kept points once with the encoder's own stages
// (encode_internal: screening, selection, SelectPoints) and then encodes them
// once per coding through EncodeKept, so every row has the same centers and
// fit; the exact error is the encoder's (the figure csrbf-info --psnr
// prints) and the decode time is DecodeFile + MakeImplicit, the work a user
// needs before evaluating f.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "codec/encode/pipeline.h"
#include "csrbf/decoder.h"
#include "tools/bench/sections.h"
#include "tools/common/ply_input.h"

namespace csrbf::bench {
namespace {

struct Coding {
  std::string name;
  CoefficientCoding coefficients;
  int normal_bits;
};

std::vector<Coding> Codings(bool quick) {
  const CoefficientCoding mode3{CoefficientMode::kLossyAdaptive, 16, 0};
  std::vector<Coding> c = {{"mode3 B16", mode3, 8}};
  if (quick) {
    c.push_back({"predicted (default K)", {CoefficientMode::kPredicted, 0, 0}, 8});
    return c;
  }
  for (int k : {8, 12, 16})
    c.push_back({"predicted K" + std::to_string(k), {CoefficientMode::kPredicted, 0, 0, k}, 8});
  for (int k : {12, 16})
    c.push_back({"predicted K" + std::to_string(k) + " nb4",
                 {CoefficientMode::kPredicted, 0, 0, k}, 4});
  return c;
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The least CPU time of `repeats` decodes to an evaluable function.
double DecodeCpuMs(const Bytes& file, int repeats) {
  double best = 1e30;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const double t0 = ThreadCpuSeconds();
    auto d = DecodeFile(file);
    if (!d.ok()) return NAN;
    auto f = d->MakeImplicit();
    if (!f.ok()) return NAN;
    best = std::min(best, ThreadCpuSeconds() - t0);
  }
  return 1e3 * best;
}

// 2,000 / 5,000 / 10,000 points of a model that has 15,000 or more, else
// 10% / 20% / 30% of it (the encoder smooths the kept points up to 30%).
std::vector<uint32_t> Counts(size_t n, bool quick) {
  if (quick) return {uint32_t(std::max<size_t>(1, n / 5))};
  if (n >= 15000) return {2000, 5000, 10000};
  std::vector<uint32_t> c;
  for (double f : {0.1, 0.2, 0.3}) c.push_back(uint32_t(std::ceil(f * double(n))));
  return c;
}

}  // namespace

Status RunPredictedCoefficients(const std::vector<std::string>& specs, const BenchConfig& c,
                                Report* r) {
  using namespace encode_internal;
  r->BeginSection("predicted", "Predicted coefficients (mode 4) against stored ones (mode 3)");
  r->Text(
      "Each row encodes the same kept points (the encoder's selection, run once per count) "
      "with one coding. `mode3 B16` stores the fitted coefficients (the former default); "
      "`predicted K` stores none: the decoder computes them as K iterations of spec §10.12 "
      "(spec §10.13); `nb4` is 4 normal bits instead of 8. fwd_rms_psnr is the exact "
      "forward RMS PSNR (every input point to the decoded surface, exact_error.h; "
      "csrbf-info --psnr), rev_rms_psnr the reverse one, taubin_psnr the paper's figure "
      "(the encoder's psnr_db). decode_ms is the least thread CPU time of " +
      std::to_string(std::max(1, c.repeats)) +
      " DecodeFile + MakeImplicit runs. pairs_per_coef is the prediction's neighbour "
      "pairs per coefficient (the mode allows 96).");
  std::string notes;
  for (const std::string& spec : specs) {
    Result<tools::InputCloud> cloud = tools::InputCloud{};
    if (spec.rfind("generated:torus-", 0) == 0) {  // --quick
      GenerateTorus(std::strtoull(spec.c_str() + 16, nullptr, 10), &cloud->positions,
                    &cloud->normals);
    } else {
      cloud = tools::LoadPointCloud(spec);
    }
    if (!cloud.ok()) {
      notes += spec + ": " + cloud.status().ToString() + ". ";
      continue;
    }
    const std::string name =
        spec.rfind("generated:", 0) == 0 ? spec.substr(10) : ModelName(spec);
    Table t{"predicted_" + name,
            name + " (" + std::to_string(cloud->positions.size()) + " points)",
            {"points", "coding", "file_bytes", "coef_bytes", "normal_bytes", "fwd_rms_psnr",
             "rev_rms_psnr", "taubin_psnr", "decode_ms", "pairs_per_coef"},
            {}};
    EncodeOptions base;
    base.measure_exact_error = true;
    base.input_triangles = cloud->triangles;
    if (Status s = ValidateEncodeInput(cloud->positions, cloud->normals, base); !s.ok()) {
      notes += name + ": " + s.ToString() + ". ";
      continue;
    }
    EncodeReport screen_rep;
    const ScreenedInput in = ScreenInput(cloud->positions, cloud->normals, base, &screen_rep);
    for (uint32_t count : Counts(in.positions.size(), c.quick)) {
      EncodeOptions o = base;
      o.target_points = count;
      EncodeReport sel_rep = screen_rep;
      auto sel = PrepareSelection(in.positions, in.normals, o, &sel_rep,
                                  SelectionSize(o, in.positions.size(), count));
      if (!sel.ok()) {
        notes += name + " " + std::to_string(count) + ": " + sel.status().ToString() + ". ";
        continue;
      }
      auto kept = SelectPoints(*sel, o, 0, &sel_rep);
      if (!kept.ok()) {
        notes += name + " " + std::to_string(count) + ": " + kept.status().ToString() + ". ";
        continue;
      }
      for (const Coding& coding : Codings(c.quick)) {
        o.coefficients = coding.coefficients;
        o.normal_bits = coding.normal_bits;
        EncodeReport rep = sel_rep;
        auto file = EncodeKept(in.positions, in.normals, *kept, o, &rep, &*sel, in.psnr_peak);
        if (!file.ok()) {
          notes += name + " " + coding.name + ": " + file.status().ToString() + ". ";
          continue;
        }
        MeasureExactQuality(*file, in, cloud->positions.size(), o, &rep);
        std::string label = coding.name;
        if (!rep.coefficient_fallback.empty()) label += " (fell back to mode 3)";
        t.AddRow({std::to_string(rep.points), label, std::to_string(rep.file_bytes),
                  std::to_string(rep.coefficient_bytes), std::to_string(rep.normal_bytes),
                  rep.exact_measured ? FormatNumber(rep.exact.forward.rms_psnr_db, 2) : "-",
                  rep.exact_measured ? FormatNumber(rep.exact.reverse.rms_psnr_db, 2) : "-",
                  FormatNumber(rep.psnr_db, 2), FormatNumber(DecodeCpuMs(*file, c.repeats), 1),
                  rep.prediction_pairs
                      ? FormatNumber(double(rep.prediction_pairs) / (2.0 * rep.points), 1)
                      : "-"});
        std::fprintf(stderr, "predicted: %s %u %s %llu B %.2f dB\n", name.c_str(), rep.points,
                     label.c_str(), (unsigned long long)rep.file_bytes,
                     rep.exact_measured ? rep.exact.forward.rms_psnr_db : 0.0);
      }
    }
    CSRBF_RETURN_IF_ERROR(r->AddTable(t));
  }
  if (!notes.empty()) r->Text("Failures: " + notes);
  return Status::Ok();
}

}  // namespace csrbf::bench
