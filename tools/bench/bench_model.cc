#include "tools/bench/bench_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "codec/encode/pipeline.h"
#include "csrbf/curvature.h"
#include "csrbf/decoder.h"
#include "csrbf/subsample.h"
#include "tools/common/ply_input.h"

namespace csrbf::bench {
namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
constexpr double kPi = 3.14159265358979323846;
double Frac(double x) { return x - std::floor(x); }
}  // namespace

void GenerateTorus(size_t n, std::vector<Vec3>* positions, std::vector<Vec3>* normals) {
  const double R = 1.0, r = 0.35;
  positions->clear();
  normals->clear();
  positions->reserve(n);
  normals->reserve(n);
  // Acceptance (R + r cos v) / (R + r) keeps about R / (R + r) of the
  // candidates; keep drawing until n points are accepted.
  for (uint64_t i = 0; positions->size() < n; ++i) {
    const double u = 2 * kPi * Frac(0.5 + double(i) * 0.6180339887498949);
    const double v = 2 * kPi * Frac(0.5 + double(i) * 0.7548776662466927);
    if (Frac(double(i) * 0.5698402909980532) > (R + r * std::cos(v)) / (R + r)) continue;
    const double rho = R + r * std::cos(v);
    positions->push_back({rho * std::cos(u), rho * std::sin(u), r * std::sin(v)});
    normals->push_back({std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v)});
  }
}

Result<Model> MakeModel(std::string name, std::string spec, std::vector<Vec3> positions,
                        std::vector<Vec3> normals) {
  Model m;
  m.name = std::move(name);
  m.spec = std::move(spec);
  m.positions = std::move(positions);
  m.normals = std::move(normals);
  if (m.positions.size() < 32 || m.positions.size() != m.normals.size())
    return Status(ErrorCode::kInvalidArgument,
                  "bench: model " + m.name + " needs >= 32 points with normals");
  for (Vec3& n : m.normals) {
    const double l = Norm(n);
    if (l > 0) n = (1.0 / l) * n;
  }
  m.transform = ComputeNormalization(m.positions);
  m.normalized = ApplyNormalization(m.transform, m.positions);
  m.peak = BoundingBoxDiagonal(m.positions);
  const auto t0 = std::chrono::steady_clock::now();
  CSRBF_ASSIGN_OR_RETURN(std::vector<PrincipalCurvatures> k,
                         EstimateCurvatures(m.normalized, m.normals, MpuOptions()));
  m.t_curvature = Since(t0);
  m.max_abs_curvature = MaxAbsCurvatures(k);
  return m;
}

std::string ModelName(const std::string& spec) {
  std::string name = spec;
  const size_t slash = name.find_last_of("/:");
  if (slash != std::string::npos) name = name.substr(slash + 1);
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".ply") == 0)
    name = name.substr(0, name.size() - 4);
  return name;
}

Result<Model> LoadModel(const std::string& spec) {
  CSRBF_ASSIGN_OR_RETURN(tools::InputCloud c, tools::LoadPointCloud(spec));
  return MakeModel(ModelName(spec), spec, std::move(c.positions), std::move(c.normals));
}

Result<Ladder> MakeLadder(const Model& m, double alpha, uint32_t min_count) {
  SubsampleOptions so;
  so.alpha = alpha;
  so.target_points = std::max<uint32_t>(min_count, 2);
  so.min_density = false;
  const auto t0 = std::chrono::steady_clock::now();
  CSRBF_ASSIGN_OR_RETURN(SubsampleResult r, Subsample(m.normalized, m.max_abs_curvature, so));
  Ladder l;
  l.seconds = Since(t0);
  l.alpha = alpha;
  l.kept = std::move(r.kept);
  l.removal_order = std::move(r.removal_order);
  l.removal_cost = std::move(r.removal_cost);
  l.sigma = r.sigma;
  l.epsilon = r.epsilon;
  return l;
}

std::vector<uint32_t> KeptAt(const Ladder& l, uint32_t count) {
  std::vector<uint32_t> kept = l.kept;
  const size_t extra = std::min<size_t>(count > kept.size() ? count - kept.size() : 0,
                                        l.removal_order.size());
  // The last removed are the first added back (spec of Subsample: nesting).
  kept.insert(kept.end(), l.removal_order.end() - std::ptrdiff_t(extra), l.removal_order.end());
  std::sort(kept.begin(), kept.end());
  return kept;
}

std::vector<uint32_t> RandomSubset(uint32_t n, uint32_t count, uint32_t seed) {
  std::vector<uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  std::mt19937_64 rng(seed);
  count = std::min(count, n);
  for (uint32_t i = 0; i < count; ++i) {
    std::uniform_int_distribution<uint32_t> d(i, n - 1);
    std::swap(idx[i], idx[d(rng)]);
  }
  idx.resize(count);
  std::sort(idx.begin(), idx.end());
  return idx;
}

EncodeRow EncodeSubset(const Model& m, std::span<const uint32_t> kept,
                       const EncodeOptions& options,
                       const encode_internal::Selection* selection) {
  EncodeRow row;
  auto out =
      encode_internal::EncodeKept(m.positions, m.normals, kept, options, &row.report, selection);
  if (!out.ok()) {
    row.error = out.status().ToString();
    return row;
  }
  row.file = std::move(*out);
  row.ok = true;
  return row;
}

Result<QualityReport> MeasureFile(const Model& m, ByteView file) {
  CSRBF_ASSIGN_OR_RETURN(DecodedFile d, DecodeFile(file));
  CSRBF_ASSIGN_OR_RETURN(Implicit f, d.MakeImplicit());
  return MeasureQuality(f, m.positions, m.peak);
}

EncodeRow EncodeForeign(const Model& m, std::span<const Vec3> positions,
                        std::span<const Vec3> normals, const EncodeOptions& options) {
  EncodeRow row;
  std::vector<uint32_t> all(positions.size());
  std::iota(all.begin(), all.end(), 0u);
  EncodeOptions opt = options;
  opt.measure_quality = false;
  auto out = encode_internal::EncodeKept(positions, normals, all, opt, &row.report);
  if (!out.ok()) {
    row.error = out.status().ToString();
    return row;
  }
  row.file = std::move(*out);
  auto q = MeasureFile(m, row.file);
  if (!q.ok()) {
    row.error = q.status().ToString();
    return row;
  }
  row.report.psnr_db = q->psnr_db;
  row.report.psnr_between_centers_db = std::nan("");
  row.report.holes = q->holes;
  row.ok = true;
  return row;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace csrbf::bench
