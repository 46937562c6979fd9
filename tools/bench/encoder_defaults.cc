// Encoder defaults (issue 14, items 11-13): what csrbf-enc does with no
// options on every model (the default point count, time, peak memory), what
// its input screening does to the same model with inverted normals or with
// gross outliers added (it should give the same file), and what the
// selection subset of large inputs (EncodeOptions::selection_points) costs
// in PSNR, forced onto models small enough to run without it.
//
// The first table runs each (model, variant) in a child process (the hidden
// --defaults-child SPEC VARIANT flag) for its peak RSS and CPU time.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tools/bench/sections.h"
#include "tools/bench/subprocess.h"
#include "tools/common/ply_input.h"

namespace csrbf::bench {
namespace {

// FNV-1a of the file: equal files, equal hashes (for "same file" columns).
uint64_t Fnv1a(ByteView b) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t c : b) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// A PLY path, builtin:NAME, or generated:torus-N (GenerateTorus, for --quick).
Result<tools::InputCloud> LoadCloud(const std::string& spec) {
  const std::string torus = "generated:torus-";
  if (spec.rfind(torus, 0) != 0) return tools::LoadPointCloud(spec);
  tools::InputCloud c;
  GenerateTorus(std::strtoull(spec.c_str() + torus.size(), nullptr, 10), &c.positions, &c.normals);
  if (c.positions.empty()) return Status(ErrorCode::kInvalidArgument, "bad spec " + spec);
  return c;
}

}  // namespace

int RunDefaultsChild(const std::string& spec, const std::string& variant) {
  auto cloud = LoadCloud(spec);
  if (!cloud.ok()) {
    std::printf("ERROR %s\n", cloud.status().ToString().c_str());
    return 1;
  }
  std::vector<Vec3>& p = cloud->positions;
  std::vector<Vec3>& n = cloud->normals;
  if (variant == "inverted") {
    for (Vec3& v : n) v = -1.0 * v;
  } else if (variant == "outliers") {
    // Three stray points at 10, 10^3 and 10^30 diagonals from the model.
    const Box b = BoundingBox(p);
    const double diag = Norm(b.hi - b.lo);
    for (double k : {10.0, 1e3, 1e30}) {
      p.push_back(b.hi + Vec3{k * diag, 0.5 * k * diag, 0});
      n.push_back({0, 0, 1});
    }
  } else if (variant != "as-given") {
    std::printf("ERROR unknown variant %s\n", variant.c_str());
    return 1;
  }
  EncodeOptions o;
  EncodeReport rep;
  auto out = Encode(p, n, o, &rep);
  if (!out.ok()) {
    std::printf("ERROR %s\n", out.status().ToString().c_str());
    return 1;
  }
  std::printf("OK %u %u %.4f %d %u %s %llu %.4f %.4f %llu\n", rep.input_points, rep.outliers,
              rep.normal_orientation, int(rep.normals_flipped), rep.points,
              rep.stop_reason.c_str(), (unsigned long long)rep.file_bytes, rep.psnr_db,
              rep.t_total, (unsigned long long)Fnv1a(*out));
  return 0;
}

Status RunEncoderDefaults(const std::vector<std::string>& specs, const BenchConfig& c,
                          Report* r) {
  r->BeginSection("defaults", "Encoder defaults: point count, input screening, selection subset");
  Table t{"defaults",
          "csrbf-enc with no options (EncodeOptions defaults), one child process per run",
          {"model", "variant", "input_points", "outliers_removed", "normal_orientation",
           "normals_flipped", "points", "stop_reason", "file_bytes", "psnr_db",
           "same_file_as_given", "encode_s", "cpu_s", "peak_rss_MB"},
          {}};
  std::string notes;
  for (const std::string& spec : specs) {
    const std::string name = ModelName(spec);
    std::string given_hash;
    for (const char* variant : {"as-given", "inverted", "outliers"}) {
      auto p = RunProcess({c.self_exe, "--defaults-child", spec, variant}, true);
      if (!p.ok() || p->exit_code != 0) {
        notes += name + " (" + variant + ") failed: " + (p.ok() ? p->output : p.status().ToString()) + " ";
        continue;
      }
      std::istringstream in(p->output);
      std::string tag, stop, hash;
      unsigned input = 0, outliers = 0, points = 0;
      int flipped = 0;
      unsigned long long bytes = 0;
      double score = 0, psnr = 0, seconds = 0;
      in >> tag >> input >> outliers >> score >> flipped >> points >> stop >> bytes >> psnr >>
          seconds >> hash;
      if (tag != "OK") {
        notes += name + ": unexpected child output. ";
        continue;
      }
      if (std::string(variant) == "as-given") given_hash = hash;
      t.AddRow({name, variant, std::to_string(input), std::to_string(outliers),
                FormatNumber(score, 3), flipped ? "yes" : "no", std::to_string(points), stop,
                std::to_string(bytes), FormatNumber(psnr, 2),
                std::string(variant) == "as-given" ? "-" : (hash == given_hash ? "yes" : "NO"),
                FormatNumber(seconds, 2), FormatNumber(p->cpu_seconds, 2),
                FormatNumber(double(p->max_rss_kb) / 1024.0, 1)});
    }
  }
  r->Text("Variants: `as-given` is the model as csrbf-enc reads it; `inverted` has every "
          "normal negated; `outliers` has three points added at 10, 10^3 and 10^30 "
          "bounding-box diagonals from the model. Screening should find the inverted normals "
          "and the outliers and give the as-given file again (same_file_as_given); a flat model "
          "scores 0 (a sheet has no inside) and keeps its normals as given, so its inverted "
          "variant is a different file. "
          "normal_orientation is the outward score of codec/encode/orientation.h (flipped at "
          "<= -0.4). encode_s is the encoder's wall time (PSNR measurement included), cpu_s "
          "and peak_rss_MB the child's, PLY reading included. " + notes);
  CSRBF_RETURN_IF_ERROR(r->AddTable(t));

  // The selection subset, forced: counts T whose 8 T is below the model
  // size, encoded with the whole model and with 8 T and 16 T points seen by
  // curvature and subsampling (PSNR always against every point).
  Table q{"selection_subset",
          "PSNR with curvature and subsampling on a uniform subset of 8 T or 16 T points "
          "(EncodeOptions::selection_points) against the whole model",
          {"model", "input_points", "count", "selection_points", "psnr_db",
           "psnr_between_centers_db", "file_bytes", "encode_s"},
          {}};
  for (const std::string& spec : specs) {
    auto cloud = LoadCloud(spec);
    if (!cloud.ok()) continue;
    const std::string name = ModelName(spec);
    const size_t n = cloud->positions.size();
    for (uint32_t count : {200u, 500u, 1000u, 2000u, 5000u}) {
      if (8 * uint64_t(count) >= n) continue;
      for (uint64_t factor : {0, 16, 8}) {
        if (factor * count >= n) continue;
        EncodeOptions o;
        o.target_points = count;
        o.selection_points = uint32_t(factor ? factor * count : n);
        EncodeReport rep;
        auto out = Encode(cloud->positions, cloud->normals, o, &rep);
        if (!out.ok()) {
          notes += name + " at " + std::to_string(count) + ": " + out.status().ToString() + " ";
          continue;
        }
        q.AddRow({name, std::to_string(n), std::to_string(count),
                  factor ? std::to_string(factor * count) : "all",
                  FormatNumber(rep.psnr_db, 2), FormatNumber(rep.psnr_between_centers_db, 2),
                  std::to_string(rep.file_bytes), FormatNumber(rep.t_total, 2)});
      }
    }
  }
  r->Text("The automatic selection size is max(200,000, 16 T), so no shared model uses a "
          "subset by default; this table forces one to see what it costs where it would "
          "apply (2M-point scans: scaling section).");
  return r->AddTable(q);
}

}  // namespace csrbf::bench
