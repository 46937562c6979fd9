#include "tools/bench/corpus_models.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "csrbf/psnr.h"
#include "tools/common/builtin_shapes.h"

namespace csrbf::bench {
namespace {

// What ../shared/data/README.md says of each test model.
const std::map<std::string, std::string>& KnownTraits() {
  static const std::map<std::string, std::string> t = {
      {"bunny", "Stanford bunny scan: holes in the base, normals from the faces"},
      {"igea", "Igea artifact scan, 134k vertices, dense and smooth"},
      {"beetle-alt", "CAD-like car body: flat panels, creases, thin parts, open (1,136 boundary edges)"},
      {"alligator", "artist mesh, strongly non-uniform density, open (433 boundary edges)"},
      {"cow", "closed, non-uniform density (thin legs, horns)"},
      {"spot", "closed, near-uniform remeshed"},
      {"teapot", "patches with boundaries (1,036 boundary edges), duplicated seam vertices"},
  };
  return t;
}

const std::map<std::string, std::string>& GeneratedTraits() {
  static const std::map<std::string, std::string> t = {
      {"adaptive", "generated: closed peanut, vertex density varying 100:1"},
      {"thin", "generated: disc 0.02 thick (radius 1) on a stem of radius 0.03: thinner than sigma"},
      {"cad", "generated: box with a cylinder on it: flat faces, sharp 90-degree edges"},
      {"noisy", "generated: torus with normal noise of sigma 0.004 (0.14% of the diagonal)"},
      {"open", "generated: wavy square sheet, open (one boundary loop)"},
      {"far", "generated: torus moved to (1e6, 1e6, 1e6)"},
  };
  return t;
}

const char* const kGenerated[] = {"adaptive", "thin", "cad", "noisy", "open", "far"};
const char* const kQuickGenerated[] = {"adaptive", "cad"};
constexpr size_t kQuickPoints = 2000;

std::vector<CorpusSize> FromFractions(size_t n, std::initializer_list<double> fractions) {
  std::vector<CorpusSize> out;
  for (double f : fractions) {
    const uint32_t k = uint32_t(std::lround(f * double(n)));
    char label[32];
    std::snprintf(label, sizeof label, "%g%%", 100 * f);
    if (k >= 32 && k < n) out.push_back({k, label});
  }
  return out;
}

std::vector<CorpusSize> FromCounts(size_t n, std::initializer_list<uint32_t> counts) {
  std::vector<CorpusSize> out;
  for (uint32_t k : counts) {
    char label[32];
    if (k % 1000 == 0) std::snprintf(label, sizeof label, "%uk", k / 1000);
    else std::snprintf(label, sizeof label, "%.1fk", k / 1000.0);
    if (k < n) out.push_back({k, label});
  }
  return out;
}

bool Small(size_t n) { return n < 20000; }

}  // namespace

std::vector<CorpusEntry> ListCorpus(const CorpusConfig& config, std::vector<std::string>* missing) {
  std::vector<CorpusEntry> all;
  if (!config.quick && !config.data_dir.empty()) {
    std::error_code ec;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(config.data_dir, ec))
      if (e.path().extension() == ".ply") files.push_back(e.path().string());
    if (ec) missing->push_back("data folder " + config.data_dir + ": " + ec.message());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      const std::string name = std::filesystem::path(f).stem().string();
      auto it = KnownTraits().find(name);
      all.push_back({name, f, it != KnownTraits().end() ? it->second : "PLY file"});
    }
  }
  if (config.quick) {
    for (const char* g : kQuickGenerated) all.push_back({g, std::string("builtin:") + g, GeneratedTraits().at(g)});
  } else {
    for (const char* g : kGenerated) all.push_back({g, std::string("builtin:") + g, GeneratedTraits().at(g)});
  }
  if (config.models.empty()) return all;
  std::vector<CorpusEntry> chosen;
  for (const CorpusEntry& e : all)
    if (config.models.count(e.name)) chosen.push_back(e);
  for (const std::string& m : config.models) {
    bool found = false;
    for (const CorpusEntry& e : all) found |= e.name == m;
    if (!found) missing->push_back("model '" + m + "' is not in the corpus");
  }
  return chosen;
}

Result<CorpusModel> LoadCorpusModel(const CorpusEntry& entry, const CorpusConfig& config) {
  CorpusModel m;
  m.entry = entry;
  Result<tools::InputCloud> c = Status(ErrorCode::kInvalidArgument, "");
  if (entry.source.rfind("builtin:", 0) == 0)
    c = tools::GenerateShape(entry.source.substr(8), config.quick ? kQuickPoints : 0);
  else
    c = tools::LoadPointCloud(entry.source);
  if (!c.ok()) return c.status();
  m.positions = std::move(c->positions);
  m.normals = std::move(c->normals);
  m.triangles = std::move(c->triangles);
  m.peak = BoundingBoxDiagonal(m.positions);
  if (m.positions.size() < 64)
    return Status(ErrorCode::kInvalidArgument, entry.name + ": too few points for the corpus");
  return m;
}

std::vector<CorpusSize> CorpusSizes(size_t n, const CorpusConfig& config) {
  if (!config.sizes.empty()) {
    std::vector<CorpusSize> out;
    for (double s : config.sizes) {
      auto part = s < 1 ? FromFractions(n, {s}) : FromCounts(n, {uint32_t(s)});
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }
  if (config.quick) return FromFractions(n, {0.1, 0.25});
  return Small(n) ? FromFractions(n, {0.1, 0.25, 0.5}) : FromCounts(n, {2000, 5000, 10000});
}

std::vector<CorpusSize> CurveSizes(size_t n, const CorpusConfig& config) {
  std::vector<CorpusSize> out = CorpusSizes(n, config);
  if (config.sizes.empty() && !config.quick) {
    auto more = Small(n) ? FromFractions(n, {0.05}) : FromCounts(n, {1000});
    out.insert(out.end(), more.begin(), more.end());
  }
  std::sort(out.begin(), out.end(), [](const CorpusSize& a, const CorpusSize& b) { return a.points < b.points; });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const CorpusSize& a, const CorpusSize& b) { return a.points == b.points; }),
            out.end());
  return out;
}

std::vector<uint32_t> FrontierTargets(size_t n, const CorpusConfig& config) {
  std::vector<CorpusSize> s;
  if (config.quick) s = FromFractions(n, {0.1, 0.3});
  else if (Small(n)) s = FromFractions(n, {0.05, 0.1, 0.175, 0.25, 0.5});
  else s = FromCounts(n, {1000, 2000, 3500, 5000, 10000});
  std::vector<uint32_t> out;
  for (const CorpusSize& c : s) out.push_back(c.points);
  return out;
}

}  // namespace csrbf::bench
