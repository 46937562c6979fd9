#include "tools/bench/corpus_measure.h"

#include <cstdio>
#include <numeric>
#include <optional>

#include "codec/encode/pipeline.h"
#include "tools/bench/baselines.h"
#include "tools/bench/bench_model.h"
#include "tools/bench/cpu_time.h"
#include "tools/bench/mesh_decimate.h"

namespace csrbf::bench {

namespace {

MeasuredSurface NewRow(std::string method, std::string setting, std::string size, uint32_t asked) {
  MeasuredSurface row;
  row.method = std::move(method);
  row.setting = std::move(setting);
  row.size = std::move(size);
  row.asked = asked;
  return row;
}

// One line per measured surface, so a long run shows its figures as it goes.
void Progress(const MeasuredSurface& m) {
  std::fprintf(stderr, "csrbf-bench:   %s %s %s: %u points, %llu B, exact fwd %.2f dB (RMS), "
               "paper %.2f dB, rev %.2f dB, %llu components, %llu boundary edges\n",
               m.method.c_str(), m.setting.c_str(), m.size.c_str(), m.points,
               (unsigned long long)m.bytes, m.quality.exact.forward.rms_psnr_db,
               m.quality.paper_psnr_db, m.quality.exact.reverse.rms_psnr_db,
               (unsigned long long)m.quality.topology.components,
               (unsigned long long)m.quality.topology.boundary_edges);
}

}  // namespace

EncodeOptions OptionsFor(const CodingSetting& s) {
  EncodeOptions o;
  o.position_bits = s.position_bits;
  o.normal_bits = s.normal_bits;
  o.coefficients = EncodeOptions().coefficients;
  o.coefficients.bits = s.coefficient_bits;
  o.fit = s.fit;
  return o;
}

ModelRun::ModelRun(const CorpusModel& model, const CorpusConfig& config, std::string work_dir)
    : model_(model), config_(config), work_dir_(std::move(work_dir)) {
  metric_.mesh_resolution = config.quick ? 48 : 256;
  metric_.reverse_samples = config.quick ? 5000 : 100000;
  metric_.max_forward_points = 0;  // every input point
  metric_.peak = model.peak;
  metric_.threads = config.threads;
  const Box box = BoundingBox(model.positions);
  origin_ = 0.5 * (box.lo + box.hi);
  centered_.reserve(model.positions.size());
  for (const Vec3& p : model.positions) centered_.push_back(p - origin_);
}

ModelRun::~ModelRun() = default;

Status ModelRun::EnsureSelection() {
  if (selection_ || !selection_status_.ok()) return selection_status_;
  const double t0 = ProcessCpuSeconds();
  const EncodeOptions defaults;
  EncodeReport rep;
  if (Status s = encode_internal::ValidateEncodeInput(model_.positions, model_.normals, defaults);
      !s.ok())
    return selection_status_ = s;
  input_ = std::make_unique<encode_internal::ScreenedInput>(
      encode_internal::ScreenInput(model_.positions, model_.normals, defaults, &rep));
  if (rep.outliers > 0 || rep.normals_flipped)
    std::fprintf(stderr, "csrbf-bench: %s: screening: %u outliers%s, normals %s\n",
                 model_.entry.name.c_str(), rep.outliers, rep.outliers_removed ? " removed" : "",
                 rep.normals_flipped ? "flipped" : "kept");
  // On every point, as Encode selects from inputs of up to
  // kSelectionMinPoints (200,000; every corpus model is smaller).
  auto s = encode_internal::PrepareSelection(input_->positions, input_->normals, defaults, &rep);
  selection_cpu_s_ = ProcessCpuSeconds() - t0;
  if (!s.ok()) selection_status_ = s.status();
  else selection_ = std::make_unique<encode_internal::Selection>(std::move(*s));
  return selection_status_;
}

MeasuredSurface ModelRun::MeasureFile(MeasuredSurface row, const Bytes& file) {
  row.bytes = file.size();
  auto q = MeasureCsrbf(file, {model_.positions, model_.normals, model_.triangles}, metric_);
  if (!q.ok()) {
    row.error = "metric: " + q.status().ToString();
    return row;
  }
  row.quality = std::move(*q);
  row.ok = true;
  Progress(row);
  return row;
}

MeasuredSurface ModelRun::EncodeSubset(MeasuredSurface row, const std::vector<uint32_t>& kept,
                                       const EncodeOptions& o, double selection_cpu_s) {
  const double t0 = ProcessCpuSeconds();
  EncodeReport rep;
  auto file = encode_internal::EncodeKept(input_->positions, input_->normals, kept, o, &rep,
                                          selection_.get(), input_->psnr_peak);
  row.encode_cpu_s = selection_cpu_s + ProcessCpuSeconds() - t0;
  if (!file.ok()) {
    row.error = file.status().ToString();
    return row;
  }
  row.points = rep.points;
  row.sigma = rep.sigma;
  return MeasureFile(std::move(row), *file);
}

const MeasuredSurface& ModelRun::Ours(const CorpusSize& size, const CodingSetting& setting) {
  const std::string key = "ours/" + setting.name + "/" + std::to_string(size.points);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  std::fprintf(stderr, "csrbf-bench: %s: ours %s at %u points\n", model_.entry.name.c_str(),
               setting.name.c_str(), size.points);
  MeasuredSurface row = NewRow("ours", setting.name, size.label, size.points);
  const EncodeOptions o = OptionsFor(setting);
  if (Status s = EnsureSelection(); !s.ok()) {
    row.error = s.ToString();
    return cache_[key] = row;
  }
  const double t0 = ProcessCpuSeconds();
  // As Encode chooses (EncodeOptions::density_exponent, automatic): each
  // candidate cost's file with the interpolating fit, the higher paper PSNR
  // kept, ties to the first; then the winner alone refitted by least squares
  // when the options' fit resolves to it.
  std::optional<MeasuredSurface> best;
  std::vector<uint32_t> best_kept;
  EncodeOptions best_options;
  for (double e : encode_internal::kCandidateDensityExponents) {
    EncodeOptions oe = o;
    oe.density_exponent = e;
    oe.fit = FitMethod::kInterpolate;
    EncodeReport rep;
    auto kept = encode_internal::SelectPoints(*selection_, oe, size.points, &rep);
    if (!kept.ok()) {
      row.error = kept.status().ToString();
      return cache_[key] = row;
    }
    MeasuredSurface m = EncodeSubset(row, *kept, oe, 0);
    if (!m.ok) return cache_[key] = m;
    if (!best || m.quality.paper_psnr_db > best->quality.paper_psnr_db) {
      best = std::move(m);
      best_kept = std::move(*kept);
      best_options = oe;
    }
  }
  if (encode_internal::ResolvedFit(o, best_kept.size(), input_->positions.size()) !=
      FitMethod::kInterpolate) {
    best_options.fit = o.fit;
    best = EncodeSubset(row, best_kept, best_options, 0);
    if (!best->ok) return cache_[key] = *best;
  }
  best->encode_cpu_s = selection_cpu_s_ + ProcessCpuSeconds() - t0;
  return cache_[key] = std::move(*best);
}

const MeasuredSurface& ModelRun::Random(const CorpusSize& size, uint32_t seed,
                                       const CodingSetting& coding) {
  const std::string key = "random/" + coding.name + "/" + std::to_string(size.points) + "/" +
                          std::to_string(seed);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  std::fprintf(stderr, "csrbf-bench: %s: uniform random at %u points, seed %u\n",
               model_.entry.name.c_str(), size.points, seed);
  MeasuredSurface row =
      NewRow("uniform random", "seed " + std::to_string(seed), size.label, size.points);
  if (Status s = EnsureSelection(); !s.ok()) {
    row.error = s.ToString();
    return cache_[key] = row;
  }
  const double t0 = ProcessCpuSeconds();
  const std::vector<uint32_t> kept =
      RandomSubset(uint32_t(input_->positions.size()), size.points, seed);
  return cache_[key] = EncodeSubset(std::move(row), kept, OptionsFor(coding),
                                    selection_cpu_s_ + ProcessCpuSeconds() - t0);
}

const MeasuredSurface& ModelRun::Decimated(const CorpusSize& size) {
  const std::string key = "decimated/" + std::to_string(size.points);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  MeasuredSurface row = NewRow("quadric decimation", "defaults", size.label, size.points);
  if (!DecimatorsAvailable()) {
    row.error = "csrbf-bench was built without VTK";
    return cache_[key] = row;
  }
  if (model_.triangles.empty()) {
    row.error = "the input has no faces";
    return cache_[key] = row;
  }
  std::fprintf(stderr, "csrbf-bench: %s: quadric decimation to %u vertices\n",
               model_.entry.name.c_str(), size.points);
  const double t0 = ProcessCpuSeconds();
  auto dec = Decimate(Decimator::kQuadricDecimation, centered_, model_.triangles, model_.normals,
                      size.points);
  if (!dec.ok()) {
    row.error = dec.status().ToString();
    return cache_[key] = row;
  }
  for (Vec3& p : dec->positions) p = p + origin_;
  std::vector<uint32_t> all(dec->positions.size());
  std::iota(all.begin(), all.end(), 0u);
  EncodeOptions o;
  o.measure_quality = false;  // MeasureFile measures against the input instead
  EncodeReport rep;
  auto file = encode_internal::EncodeKept(dec->positions, dec->normals, all, o, &rep);
  row.encode_cpu_s = ProcessCpuSeconds() - t0;
  if (!file.ok()) {
    row.error = file.status().ToString();
    return cache_[key] = row;
  }
  row.points = rep.points;
  row.sigma = rep.sigma;
  return cache_[key] = MeasureFile(std::move(row), *file);
}

std::vector<MeasuredSurface> ModelRun::DracoMeshes(std::string* note) {
  std::vector<MeasuredSurface> out;
  if (model_.triangles.empty()) {
    *note = "The input has no faces: no Draco-mesh frontier.";
    return out;
  }
  struct Job {
    std::string size;
    uint32_t target;  // 0: the full mesh
    int qp;
  };
  std::vector<Job> jobs;
  const std::vector<int> qps = config_.quick ? std::vector<int>{10, 12} : std::vector<int>{10, 12, 14};
  const std::vector<int> full_qps = config_.quick ? std::vector<int>{10} : std::vector<int>{8, 10, 12};
  if (DecimatorsAvailable()) {
    for (uint32_t t : FrontierTargets(model_.positions.size(), config_))
      for (int qp : qps) jobs.push_back({std::to_string(t), t, qp});
  } else {
    *note = "csrbf-bench was built without VTK: the frontier has the full mesh only.";
  }
  for (int qp : full_qps) jobs.push_back({"full", 0, qp});
  uint32_t decimated_for = ~0u;
  DecimatedMesh dm;
  for (const Job& j : jobs) {
    MeasuredSurface row = NewRow("Draco mesh", "qp " + std::to_string(j.qp), j.size, j.target);
    std::span<const Vec3> v = centered_;
    std::span<const std::array<uint32_t, 3>> t = model_.triangles;
    double decimate_s = 0;
    if (j.target > 0) {
      if (decimated_for != j.target) {
        // One pass, as a user runs the filter (a target reduction of
        // 1 - target / vertices).
        auto d = DecimateToMesh(Decimator::kQuadricDecimation, centered_, model_.triangles,
                                j.target, 1);
        if (!d.ok()) {
          row.error = d.status().ToString();
          out.push_back(row);
          continue;
        }
        dm = std::move(*d);
        decimated_for = j.target;
      }
      v = dm.vertices;
      t = dm.triangles;
      decimate_s = dm.seconds;
    }
    std::fprintf(stderr, "csrbf-bench: %s: Draco mesh, %zu vertices, qp %d\n",
                 model_.entry.name.c_str(), v.size(), j.qp);
    auto drc = DracoMeshRoundTrip(work_dir_, "rd_" + model_.entry.name, v, t, j.qp);
    if (!drc.ok()) {
      if (drc.status().code() == ErrorCode::kUnsupportedFeature) {
        *note = "Draco-mesh frontier not measured: " + drc.status().ToString();
        return {};
      }
      row.error = drc.status().ToString();
      out.push_back(row);
      continue;
    }
    row.bytes = drc->bytes;
    row.points = uint32_t(drc->vertices.size());
    row.encode_cpu_s = decimate_s + drc->encode_seconds;
    TriangleMesh mesh;
    mesh.vertices = std::move(drc->vertices);
    for (Vec3& p : mesh.vertices) p = p + origin_;
    mesh.triangles = std::move(drc->triangles);
    auto q = MeasureMesh(mesh, {model_.positions, model_.normals, model_.triangles}, metric_);
    if (!q.ok()) {
      row.error = "metric: " + q.status().ToString();
    } else {
      row.quality = std::move(*q);
      row.quality.decode_cpu_s = drc->decode_seconds;
      row.ok = true;
      Progress(row);
    }
    out.push_back(row);
  }
  return out;
}

}  // namespace csrbf::bench
