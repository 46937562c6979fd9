#include "csrbf/encoder.h"

#include "codec/encode/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "csrbf/container.h"
#include "csrbf/csrbf_fit.h"
#include "csrbf/curvature.h"
#include "csrbf/implicit.h"
#include "csrbf/normalize.h"
#include "csrbf/normal_coder.h"
#include "csrbf/offsurface.h"
#include "csrbf/offsurface_coder.h"
#include "csrbf/position_coder.h"
#include "csrbf/psnr.h"
#include "csrbf/subsample.h"
#include "csrbf/support_size.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Status ValidateInput(std::span<const Vec3> positions, std::span<const Vec3> normals) {
  if (positions.empty()) return Status(ErrorCode::kInvalidArgument, "encoder: the input has no points");
  if (positions.size() != normals.size())
    return Status(ErrorCode::kInvalidArgument, "encoder: positions and normals differ in count");
  if (positions.size() > kSpecMaxPoints)
    return Status(ErrorCode::kLimitExceeded,
                  "encoder: " + std::to_string(positions.size()) + " points exceed the format maximum " +
                      std::to_string(kSpecMaxPoints) + "; subsample first");
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vec3& p = positions[i];
    const Vec3& n = normals[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status(ErrorCode::kInvalidArgument,
                    "encoder: point " + std::to_string(i) + " has a non-finite coordinate");
    const double len = Norm(n);
    if (!std::isfinite(len) || !(len > 0))
      return Status(ErrorCode::kInvalidArgument,
                    "encoder: point " + std::to_string(i) + " has a zero or non-finite normal");
  }
  return Status::Ok();
}

// The bounding box of the points, as the quantization box of spec §5.2. A
// degenerate axis keeps extent 0 (every cell coordinate 0 there).
void BoundingBox(std::span<const Vec3> pts, Vec3* lo, Vec3* extent) {
  Vec3 a = pts[0], b = pts[0];
  for (const Vec3& p : pts)
    for (int k = 0; k < 3; ++k) {
      a[k] = std::min(a[k], p[k]);
      b[k] = std::max(b[k], p[k]);
    }
  *lo = a;
  for (int k = 0; k < 3; ++k) (*extent)[k] = b[k] - a[k];
}

Vec3 Unit(const Vec3& n) { return (1.0 / Norm(n)) * n; }

// SmoothKept's largest move, normalized units (bbox diagonal 1): a guard
// against a stray MPU patch far from the data (where f is an extrapolated
// quadric); the noise of a scan is orders of magnitude smaller (on the bunny
// every kept point moves by far less and all of them move).
constexpr double kMaxSmoothingMove = 0.01;

}  // namespace

namespace encode_internal {

Status ValidateEncodeInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           const EncodeOptions& opt) {
  CSRBF_RETURN_IF_ERROR(ValidateInput(positions, normals));
  CSRBF_RETURN_IF_ERROR(ValidateCoefficientCoding(opt.coefficients));
  if (opt.position_bits < kSpecMinPositionBits || opt.position_bits > kSpecMaxPositionBits)
    return Status(ErrorCode::kInvalidArgument, "encoder: position bits must be 1..24");
  if (opt.normal_bits < kSpecMinNormalBits || opt.normal_bits > kSpecMaxNormalBits)
    return Status(ErrorCode::kInvalidArgument, "encoder: normal bits must be 2..16");
  if (!(opt.alpha >= 0) || !(opt.beta > 0) || !std::isfinite(opt.alpha) || !std::isfinite(opt.beta))
    return Status(ErrorCode::kInvalidArgument,
                  "encoder: alpha must be finite and >= 0 (0 = automatic), beta finite and > 0");
  if (uint8_t(opt.kernel) > uint8_t(Kernel::kC6))
    return Status(ErrorCode::kInvalidArgument, "encoder: unknown kernel");
  return Status::Ok();
}

Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep) {
  // Curvature and eq. 9 run in normalized coordinates (bbox diagonal 1), so
  // that alpha and epsilon mean the same on every model.
  Selection s;
  s.transform = ComputeNormalization(positions);
  s.normalized = ApplyNormalization(s.transform, positions);
  std::vector<Vec3> unit(positions.size());
  for (size_t i = 0; i < unit.size(); ++i) unit[i] = Unit(normals[i]);
  if (opt.progress) opt.progress("curvature", 0.0);
  auto t0 = Clock::now();
  // EstimateCurvatures in two steps, keeping the implicit for SmoothKept.
  const MpuOptions mpu_options;
  CSRBF_ASSIGN_OR_RETURN(MpuImplicit mpu, MpuImplicit::Build(s.normalized, unit, mpu_options));
  s.max_curvature = MaxAbsCurvatures(CurvaturesOf(mpu, s.normalized, mpu_options.threads));
  s.surface = std::make_shared<const MpuImplicit>(std::move(mpu));
  rep->t_curvature = Since(t0);
  return s;
}

Result<std::vector<uint32_t>> SelectPoints(const Selection& s, const EncodeOptions& opt,
                                           uint32_t target_points, EncodeReport* rep) {
  if (opt.progress) opt.progress("subsampling", 0.3);
  auto t0 = Clock::now();
  SubsampleOptions so;
  so.alpha = opt.alpha;  // 0: the subsampler picks alpha from the target
  if (opt.epsilon_relative >= 0) so.epsilon_relative = opt.epsilon_relative;
  if (target_points > 0) {
    so.target_points = target_points;
  } else {
    so.target_points = opt.target_points;
    so.target_ratio = opt.target_points ? 0 : opt.target_ratio;
  }
  // Points alone in their support are kept (the paper's minimal density):
  // removing them opens holes. The run may then stop above the target, and
  // the report says so.
  so.min_density = true;
  CSRBF_ASSIGN_OR_RETURN(SubsampleResult sr, Subsample(s.normalized, s.max_curvature, so));
  // The automatic alpha aims the minimal density just below the target but
  // can land a little above it; then widen the support (the minimal-density
  // count falls as 1 / alpha^2) so that the count asked for is met.
  const uint64_t want = so.target_points ? so.target_points
                        : uint64_t(std::ceil(so.target_ratio * double(s.normalized.size())));
  for (int retry = 0; retry < 4 && opt.alpha == 0 && want > 0 && sr.kept.size() > want &&
                      sr.stop_reason == SubsampleResult::StopReason::kMinimalDensity;
       ++retry) {
    so.alpha = sr.alpha * std::sqrt(double(sr.kept.size()) / double(want)) * 1.05;
    CSRBF_ASSIGN_OR_RETURN(sr, Subsample(s.normalized, s.max_curvature, so));
  }
  rep->t_subsample = Since(t0);
  rep->stop_reason = sr.stop_reason == SubsampleResult::StopReason::kMinimalDensity
                         ? "minimal-density" : "target";
  rep->sigma_subsample = s.transform.InvertLength(sr.sigma);
  return std::move(sr.kept);
}

KeptGeometry SmoothKept(const MpuImplicit& surface, const NormalizeTransform& transform,
                        std::span<const Vec3> positions, std::span<const Vec3> normals,
                        std::span<const uint32_t> kept, double max_move, bool positions_too,
                        bool normals_too) {
  KeptGeometry g;
  g.positions.resize(kept.size());
  g.normals.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    const Vec3 p0 = transform.Apply(positions[kept[i]]);
    const Vec3 n0 = Unit(normals[kept[i]]);
    g.positions[i] = positions[kept[i]];
    g.normals[i] = n0;
    Vec3 q = p0;
    bool ok = true;
    for (int step = 0; step < (positions_too ? 2 : 0) && ok; ++step) {
      const ImplicitJet jet = surface.Evaluate(q);
      const double g2 = Dot(jet.gradient, jet.gradient);
      ok = std::fabs(jet.value) < 1e29 && g2 > 0 && std::isfinite(g2);
      if (ok) q = q - (jet.value / g2) * jet.gradient;
    }
    if (!ok || !(Norm(q - p0) <= max_move)) continue;
    Vec3 n = n0;
    if (normals_too) {
      const ImplicitJet jet = surface.Evaluate(q);
      const double len = Norm(jet.gradient);
      // The MPU is positive outside, where the input normals point; a
      // gradient against the input normal means the fit is wrong there.
      if (!(std::fabs(jet.value) < 1e29 && len > 0 && Dot(jet.gradient, n0) > 0)) continue;
      n = (1.0 / len) * jet.gradient;
    }
    g.positions[i] = transform.Invert(q);
    g.normals[i] = n;
    ++g.moved;
  }
  return g;
}

Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep_out, const Selection* selection) {
  EncodeReport& rep = *rep_out;
  rep.input_points = uint32_t(positions.size());
  rep.kept_points = uint32_t(kept.size());
  // 2. Quantize (spec §5.2, §8.1) and merge points that share a cell.
  if (opt.progress) opt.progress("geometry", 0.5);
  auto t0 = Clock::now();
  std::vector<Vec3> kept_pos(kept.size()), kept_nrm(kept.size());
  const bool smooth = selection && selection->surface &&
                      (opt.smooth_centers || opt.smooth_normals) &&
                      double(kept.size()) <= opt.smooth_max_kept_fraction * double(positions.size());
  if (smooth) {
    KeptGeometry g = SmoothKept(*selection->surface, selection->transform, positions, normals,
                                kept, kMaxSmoothingMove, opt.smooth_centers, opt.smooth_normals);
    kept_pos = std::move(g.positions);
    kept_nrm = std::move(g.normals);
    rep.smoothed_points = g.moved;
  } else {
    for (size_t i = 0; i < kept.size(); ++i) {
      kept_pos[i] = positions[kept[i]];
      kept_nrm[i] = Unit(normals[kept[i]]);
    }
  }
  Header h;
  BoundingBox(kept_pos, &h.bbox_min, &h.bbox_extent);
  // spec §4.3: a decoder refuses coordinates beyond 2^64 (model units).
  for (int a = 0; a < 3; ++a) {
    if (!(std::fabs(h.bbox_min[a]) <= kSpecMaxMagnitude &&
          std::fabs(h.bbox_min[a] + h.bbox_extent[a]) <= kSpecMaxMagnitude))
      return Status(ErrorCode::kInvalidArgument,
                    "encoder: a kept point lies beyond 2^64 (1.8e19) on one axis, the format's "
                    "limit (spec §4.3); move or scale the model");
  }
  h.position_bits = uint8_t(opt.position_bits);
  QuantizationGrid grid{h.bbox_min, h.bbox_extent, opt.position_bits};
  MergedCells merged = QuantizeAndMerge(kept_pos, grid);
  rep.merged_points = merged.merged_points;
  const uint32_t n = uint32_t(merged.cells.size());
  // A merged cell carries the mean of its points' unit normals (the first
  // point's when they cancel).
  std::vector<Vec3> cell_normals(n);
  for (uint32_t c = 0; c < n; ++c) {
    Vec3 sum;
    for (uint32_t i : merged.members[c]) sum = sum + kept_nrm[i];
    cell_normals[c] = Norm(sum) > 1e-12 ? Unit(sum) : kept_nrm[merged.members[c][0]];
  }
  h.point_count = n;
  h.center_count = 2 * n;

  // 3. Positions: the set coder chooses the order; everything follows it.
  std::vector<uint32_t> order;
  CSRBF_ASSIGN_OR_RETURN(Bytes posn, EncodePositions(opt.position_scheme, opt.position_bits,
                                                     merged.cells, &order));
  std::vector<Vec3> p_hat(n), n_in(n);
  for (uint32_t k = 0; k < n; ++k) {
    p_hat[k] = DequantizePosition(merged.cells[order[k]], grid);
    n_in[k] = cell_normals[order[k]];
  }
  std::vector<Vec3> n_hat;
  CSRBF_ASSIGN_OR_RETURN(Bytes norm_stream, EncodeNormals(opt.normal_scheme, opt.normal_bits,
                                                          p_hat, n_in, &n_hat));
  rep.t_geometry = Since(t0);

  if (opt.progress) opt.progress("fit", 0.6);
  // 4. Support, off-surface centers and the fit, all on the decoded geometry.
  t0 = Clock::now();
  auto sigma_rec = RecommendedSupportSize(p_hat);
  // kInvalidArgument: too few or coincident points, handled below; anything
  // else (out of memory) is the encoder's failure too.
  if (!sigma_rec.ok() && sigma_rec.status().code() != ErrorCode::kInvalidArgument)
    return sigma_rec.status();
  h.sigma = sigma_rec.ok() ? opt.beta * *sigma_rec : 0.0;
  if (!(h.sigma > 0) || !std::isfinite(h.sigma)) {
    // One point, or all points in one spot: any positive support will do.
    double diag = Norm(h.bbox_extent);
    h.sigma = diag > 0 ? diag : 1.0;
  }
  if (!(h.sigma <= kSpecMaxMagnitude))
    return Status(ErrorCode::kInvalidArgument,
                  "encoder: the support sigma exceeds 2^64, the format's limit (spec §4.3); "
                  "scale the model down or lower beta");
  h.delta = DefaultDelta(p_hat, h.sigma);
  std::vector<uint8_t> halvings = ChooseHalvings(p_hat, n_hat, h.delta);
  rep.halved_offsurface = uint32_t(std::count_if(halvings.begin(), halvings.end(),
                                                 [](uint8_t v) { return v != 0; }));
  h.offsurface_rule = rep.halved_offsurface ? OffSurfaceRule::kHalvings : OffSurfaceRule::kUniform;
  if (h.offsurface_rule == OffSurfaceRule::kUniform) halvings.assign(n, 0);
  CSRBF_ASSIGN_OR_RETURN(std::vector<Vec3> centers, BuildCenters(p_hat, n_hat, h.delta, halvings));
  CSRBF_ASSIGN_OR_RETURN(std::vector<double> targets, BuildTargets(n, h.delta, halvings));
  FitOptions fo;
  fo.kernel = opt.kernel;
  fo.sigma = h.sigma;
  FitReport fr;
  CSRBF_ASSIGN_OR_RETURN(std::vector<double> lambda, SolveCsrbf(centers, targets, fo, &fr));
  rep.fit_relative_residual = fr.relative_residual;
  rep.solver = fr.solver;
  rep.t_fit = Since(t0);

  if (opt.progress) opt.progress("coefficients", 0.85);
  // 5. Coefficients: float32 as stored (spec §10), coded.
  t0 = Clock::now();
  std::vector<float> lambda32(lambda.size());
  for (size_t j = 0; j < lambda.size(); ++j) {
    lambda32[j] = float(lambda[j]);
    if (!std::isfinite(lambda32[j]))
      return Status(ErrorCode::kNumericalFailure,
                    "encoder: coefficient " + std::to_string(j) + " overflows float32");
  }
  std::vector<float> decoded_lambda;
  CSRBF_ASSIGN_OR_RETURN(
      Bytes coef,
      EncodeCoefficients(opt.coefficients, lambda32,
                         CoefficientGeometry(p_hat, n_hat, halvings, opt.kernel, h.sigma, h.delta),
                         &decoded_lambda));
  rep.t_coefficients = Since(t0);
  h.kernel = opt.kernel;
  h.position_scheme = opt.position_scheme;
  h.normal_scheme = opt.normal_scheme;
  h.normal_bits = uint8_t(opt.normal_bits);
  h.coefficient_mode = opt.coefficients.mode;
  h.coefficient_bits = uint8_t(opt.coefficients.bits);
  h.ppm_order = uint8_t(opt.coefficients.ppm_order);

  // 6. The file.
  Bytes out;
  ContainerWriter w(AppendTo(&out));
  CSRBF_RETURN_IF_ERROR(w.WriteHeader(h));
  std::string meta = "encoder=libcsrbfcodec\n" + opt.meta;
  CSRBF_RETURN_IF_ERROR(w.WriteChunk(kTagMeta, AsBytes(meta)));
  auto sized = [&](uint64_t* bytes, ChunkTag tag, const Bytes& payload) {
    *bytes = std::max<uint64_t>(payload.size(), MinStreamPayload(n));
    return w.WriteChunk(tag, payload);
  };
  CSRBF_RETURN_IF_ERROR(sized(&rep.position_bytes, kTagPositions, posn));
  CSRBF_RETURN_IF_ERROR(sized(&rep.normal_bytes, kTagNormals, norm_stream));
  if (h.offsurface_rule == OffSurfaceRule::kHalvings) {
    CSRBF_ASSIGN_OR_RETURN(Bytes offs, EncodeHalvings(halvings));
    CSRBF_RETURN_IF_ERROR(sized(&rep.halving_bytes, kTagHalvings, offs));
  }
  CSRBF_RETURN_IF_ERROR(sized(&rep.coefficient_bytes, kTagCoefficients, coef));
  CSRBF_RETURN_IF_ERROR(w.Finish());
  rep.file_bytes = out.size();
  rep.points = n;
  rep.sigma = h.sigma;
  rep.delta = h.delta;

  // 7. Quality of exactly what the decoder will rebuild.
  if (opt.measure_quality) {
    if (opt.progress) opt.progress("quality", 0.9);
    t0 = Clock::now();
    CSRBF_ASSIGN_OR_RETURN(Implicit f, Implicit::Create(h.kernel, h.sigma, centers, decoded_lambda));
    // Kept input points became centers (up to quantization): the second PSNR
    // figure leaves them out (fit/implicit/include/csrbf/psnr.h).
    std::vector<uint8_t> is_center(positions.size(), 0);
    for (uint32_t i : kept) is_center[i] = 1;
    QualityReport q = MeasureQuality(f, positions, BoundingBoxDiagonal(positions), is_center);
    rep.psnr_db = q.psnr_db;
    rep.psnr_between_centers_db = q.psnr_between_centers_db;
    rep.holes = q.holes;
    rep.t_quality = Since(t0);
  }
  return out;
}

}  // namespace encode_internal

namespace {

Result<Bytes> EncodeUnguarded(std::span<const Vec3> positions, std::span<const Vec3> normals,
                     const EncodeOptions& opt, EncodeReport* report_out) {
  using namespace encode_internal;
  const auto t_start = Clock::now();
  EncodeReport rep;
  CSRBF_RETURN_IF_ERROR(ValidateEncodeInput(positions, normals, opt));
  const bool subsample = opt.target_points > 0 || opt.target_ratio > 0 || opt.min_density;
  std::vector<uint32_t> kept;
  std::optional<Selection> s;  // its MPU surface also smooths the kept points
  if (subsample && positions.size() > 1 && opt.target_points < positions.size()) {
    CSRBF_ASSIGN_OR_RETURN(s, PrepareSelection(positions, normals, opt, &rep));
    CSRBF_ASSIGN_OR_RETURN(kept, SelectPoints(*s, opt, 0, &rep));
  } else {
    // Every point kept: nothing to gain from smoothing (the input is the data).
    kept.resize(positions.size());
    std::iota(kept.begin(), kept.end(), 0u);
    rep.stop_reason = "all-points";
  }
  CSRBF_ASSIGN_OR_RETURN(Bytes out,
                         EncodeKept(positions, normals, kept, opt, &rep, s ? &*s : nullptr));
  rep.t_total = Since(t_start);
  if (opt.progress) opt.progress("done", 1.0);
  if (report_out) *report_out = rep;
  return out;
}

}  // namespace

Result<Bytes> Encode(std::span<const Vec3> positions, std::span<const Vec3> normals,
                     const EncodeOptions& opt, EncodeReport* report_out) {
  return GuardApi("Encode", [&] { return EncodeUnguarded(positions, normals, opt, report_out); });
}

Status Encode(std::span<const Vec3> positions, std::span<const Vec3> normals,
              const EncodeOptions& opt, const ByteSink& sink, EncodeReport* report) {
  CSRBF_ASSIGN_OR_RETURN(Bytes file, Encode(positions, normals, opt, report));
  return GuardApi("Encode", [&] { return sink(file); });
}

}  // namespace csrbf
