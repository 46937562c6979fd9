#include "tools/bench/corpus_cache.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <unistd.h>

namespace csrbf::bench {
namespace {

constexpr char kMagic[] = "csrbf-bench corpus results 1";

std::string Clean(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void Row(std::ostream& out, const char* list, const MeasuredSurface& m) {
  const ExactErrorReport& e = m.quality.exact;
  const MeshTopology& t = m.quality.topology;
  const std::vector<std::string> f = {
      "R", list, Clean(m.method), Clean(m.setting), Clean(m.size), std::to_string(m.asked),
      std::to_string(m.points), std::to_string(m.bytes), m.ok ? "1" : "0", Clean(m.error),
      Num(m.quality.paper_psnr_db), std::to_string(m.quality.holes), Num(e.forward.rms_psnr_db),
      Num(e.forward.psnr_db), Num(e.reverse.rms_psnr_db), Num(e.symmetric_psnr_db),
      Num(e.hausdorff), std::to_string(e.forward_unreachable), std::to_string(t.components),
      std::to_string(t.boundary_edges), std::to_string(t.nonmanifold_edges),
      Num(m.quality.decode_cpu_s), Num(m.quality.metric_cpu_s), Num(m.sigma), Num(m.encode_cpu_s)};
  for (size_t i = 0; i < f.size(); ++i) out << (i ? "\t" : "") << f[i];
  out << "\n";
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  std::string x;
  while (std::getline(in, x, '\t')) f.push_back(x);
  if (!line.empty() && line.back() == '\t') f.push_back("");
  return f;
}

double D(const std::string& s) { return std::strtod(s.c_str(), nullptr); }
uint64_t U(const std::string& s) { return std::strtoull(s.c_str(), nullptr, 10); }

}  // namespace

std::string CacheKey(const CorpusConfig& config, bool corpus, bool rd) {
  std::ostringstream k;
  k << (config.quick ? "quick" : "full") << (corpus ? " corpus" : "") << (rd ? " rd" : "")
    << " seeds " << config.random_seeds << " sizes";
  for (double s : config.sizes) k << " " << Num(s);
  return k.str();
}

Status SaveModelResults(const std::string& path, const std::string& key, const ModelResults& r) {
  std::ostringstream out;
  out << kMagic << "\n" << "K\t" << Clean(key) << "\n";
  out << "M\t" << Clean(r.entry.name) << "\t" << Clean(r.entry.source) << "\t" << Clean(r.entry.traits)
      << "\t" << Clean(r.error) << "\t" << r.points << "\t" << r.triangles << "\t" << Num(r.peak)
      << "\t" << r.mesh_resolution << "\t" << r.reverse_samples << "\t" << Clean(r.draco_note) << "\n";
  for (const CorpusSize& s : r.sizes) out << "S\t" << s.points << "\t" << Clean(s.label) << "\n";
  for (const MeasuredSurface& m : r.corpus) Row(out, "corpus", m);
  for (const MeasuredSurface& m : r.ours) Row(out, "ours", m);
  for (const MeasuredSurface& m : r.settings) Row(out, "settings", m);
  for (const MeasuredSurface& m : r.cheap) Row(out, "cheap", m);
  for (const MeasuredSurface& m : r.draco) Row(out, "draco", m);
  const std::string tmp = path + ".tmp-" + std::to_string(getpid());
  CSRBF_RETURN_IF_ERROR(WriteTextFile(tmp, out.str()));
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return Status(ErrorCode::kIoError, "cannot rename " + tmp + " to " + path);
  return Status::Ok();
}

Result<ModelResults> LoadModelResults(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) return Status(ErrorCode::kIoError, "no saved results at " + path);
  std::string line;
  if (!std::getline(in, line) || line != kMagic)
    return Status(ErrorCode::kCorrupt, path + ": not a csrbf-bench results file");
  if (!std::getline(in, line) || line != "K\t" + Clean(key))
    return Status(ErrorCode::kInvalidArgument, path + ": measured with other settings");
  ModelResults r;
  bool have_model = false;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Fields(line);
    if (f.empty()) continue;
    if (f[0] == "M" && f.size() == 11) {
      r.entry = {f[1], f[2], f[3]};
      r.error = f[4];
      r.points = U(f[5]);
      r.triangles = U(f[6]);
      r.peak = D(f[7]);
      r.mesh_resolution = int(U(f[8]));
      r.reverse_samples = U(f[9]);
      r.draco_note = f[10];
      have_model = true;
    } else if (f[0] == "S" && f.size() == 3) {
      r.sizes.push_back({uint32_t(U(f[1])), f[2]});
    } else if (f[0] == "R" && f.size() == 25) {
      MeasuredSurface m;
      m.method = f[2];
      m.setting = f[3];
      m.size = f[4];
      m.asked = uint32_t(U(f[5]));
      m.points = uint32_t(U(f[6]));
      m.bytes = U(f[7]);
      m.ok = f[8] == "1";
      m.error = f[9];
      m.quality.paper_psnr_db = D(f[10]);
      m.quality.holes = U(f[11]);
      ExactErrorReport& e = m.quality.exact;
      e.forward.rms_psnr_db = D(f[12]);
      e.forward.psnr_db = D(f[13]);
      e.reverse.rms_psnr_db = D(f[14]);
      e.symmetric_psnr_db = D(f[15]);
      e.hausdorff = D(f[16]);
      e.forward_unreachable = U(f[17]);
      m.quality.topology.components = U(f[18]);
      m.quality.topology.boundary_edges = U(f[19]);
      m.quality.topology.nonmanifold_edges = U(f[20]);
      m.quality.decode_cpu_s = D(f[21]);
      m.quality.metric_cpu_s = D(f[22]);
      m.sigma = D(f[23]);
      m.encode_cpu_s = D(f[24]);
      std::vector<MeasuredSurface>* list = f[1] == "corpus"     ? &r.corpus
                                           : f[1] == "ours"     ? &r.ours
                                           : f[1] == "settings" ? &r.settings
                                           : f[1] == "cheap"    ? &r.cheap
                                           : f[1] == "draco"    ? &r.draco
                                                                : nullptr;
      if (!list) return Status(ErrorCode::kCorrupt, path + ": unknown list " + f[1]);
      list->push_back(std::move(m));
    } else {
      return Status(ErrorCode::kCorrupt, path + ": bad line '" + line.substr(0, 40) + "'");
    }
  }
  if (!have_model) return Status(ErrorCode::kCorrupt, path + ": no model line");
  return r;
}

}  // namespace csrbf::bench
