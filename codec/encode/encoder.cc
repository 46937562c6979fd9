#include "csrbf/encoder.h"

#include "codec/encode/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "csrbf/coefficient_coder.h"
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

std::string_view FitMethodName(FitMethod m) {
  switch (m) {
    case FitMethod::kInterpolate: return "interpolate";
    case FitMethod::kLeastSquares: return "least-squares";
    case FitMethod::kAutomatic: return "automatic";
  }
  return "unknown";
}
namespace {

using encode_internal::Clock;
using encode_internal::Since;
using encode_internal::Unit;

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
  CSRBF_RETURN_IF_ERROR(ValidateCoefficientCoding(CodingFor(opt, FitMethod::kLeastSquares)));
  if (opt.position_bits < kSpecMinPositionBits || opt.position_bits > kSpecMaxPositionBits)
    return Status(ErrorCode::kInvalidArgument, "encoder: position bits must be 1..24");
  if (opt.normal_bits < kSpecMinNormalBits || opt.normal_bits > kSpecMaxNormalBits)
    return Status(ErrorCode::kInvalidArgument, "encoder: normal bits must be 2..16");
  if (!(opt.alpha >= 0) || !(opt.beta > 0) || !std::isfinite(opt.alpha) || !std::isfinite(opt.beta))
    return Status(ErrorCode::kInvalidArgument,
                  "encoder: alpha must be finite and >= 0 (0 = automatic), beta finite and > 0");
  if (uint8_t(opt.kernel) > uint8_t(Kernel::kC6))
    return Status(ErrorCode::kInvalidArgument, "encoder: unknown kernel");
  if (opt.fit != FitMethod::kInterpolate && opt.fit != FitMethod::kLeastSquares &&
      opt.fit != FitMethod::kAutomatic)
    return Status(ErrorCode::kInvalidArgument, "encoder: unknown fit method");
  if (opt.fit == FitMethod::kLeastSquares && opt.coefficients.mode == CoefficientMode::kPredicted)
    return Status(ErrorCode::kInvalidArgument,
                  "encoder: least-squares coefficients need a mode that stores them; the "
                  "predicted mode's decoder computes the interpolating ones (spec §10.13)");
  if (opt.fit != FitMethod::kInterpolate && opt.least_squares_max_points == 0)
    return Status(ErrorCode::kInvalidArgument, "encoder: least_squares_max_points must be > 0");
  return Status::Ok();
}

CoefficientCoding CodingFor(const EncodeOptions& opt, FitMethod resolved_fit) {
  CoefficientCoding c = opt.coefficients;
  if (c.mode == CoefficientMode::kLossyAdaptive && c.bits == kCoefficientBitsByFit)
    c.bits = DefaultCoefficientCoding(resolved_fit == FitMethod::kLeastSquares).bits;
  return c;
}

FitMethod ResolvedFit(const EncodeOptions& opt, size_t kept, size_t input_points) {
  if (opt.fit != FitMethod::kAutomatic) return opt.fit;
  // The predicted mode's decoder computes the interpolating lambda (spec
  // §10.13); with every input point kept the data rows are the surface
  // centers again, so least squares would only reweight the interpolation.
  const bool applies = opt.coefficients.mode != CoefficientMode::kPredicted && kept < input_points;
  return applies ? FitMethod::kLeastSquares : FitMethod::kInterpolate;
}

Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep_out, const Selection* selection,
                         double psnr_peak) {
  EncodeReport& rep = *rep_out;
  rep.input_points = uint32_t(positions.size());
  rep.kept_points = uint32_t(kept.size());
  // 2. Quantize (spec §5.2, §8.1) and merge points that share a cell.
  if (opt.progress) opt.progress("geometry", kProgressGeometry);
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

  if (opt.progress) opt.progress("fit", kProgressFit);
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
  rep.fit = ResolvedFit(opt, kept.size(), positions.size());
  if (rep.fit == FitMethod::kLeastSquares) {
    std::vector<Vec3> data;
    for (uint32_t i : UniformSubset(positions.size(), opt.least_squares_max_points))
      data.push_back(positions[i]);
    FitReport lr;
    CSRBF_ASSIGN_OR_RETURN(lambda, SolveCsrbfLeastSquares(centers, targets, data, fo,
                                                          opt.least_squares, lambda, &lr));
    rep.least_squares_points = uint32_t(data.size());
    rep.least_squares_iterations = lr.iterations;
    rep.least_squares_relative_residual = lr.relative_residual;
  }
  rep.t_fit = Since(t0);

  if (opt.progress) opt.progress("coefficients", kProgressCoefficients);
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
  const CoefficientGeometry coef_geometry(centers, targets, opt.kernel, h.sigma);
  rep.coefficients = CodingFor(opt, rep.fit);
  Result<Bytes> coef = EncodeCoefficients(rep.coefficients, lambda32, coef_geometry,
                                          &decoded_lambda, &rep.prediction_pairs);
  if (!coef.ok() && coef.status().code() == ErrorCode::kLimitExceeded &&
      rep.coefficients.mode == CoefficientMode::kPredicted) {
    // spec §10.13: the support is too wide for the predicted mode's pair
    // budget; the fitted coefficients are stored instead.
    rep.coefficients = kPredictedModeFallback;
    rep.coefficient_fallback = coef.status().message();
    coef = EncodeCoefficients(rep.coefficients, lambda32, coef_geometry, &decoded_lambda);
  }
  if (!coef.ok()) return coef.status();
  rep.t_coefficients = Since(t0);
  h.kernel = opt.kernel;
  h.position_scheme = opt.position_scheme;
  h.normal_scheme = opt.normal_scheme;
  h.normal_bits = uint8_t(opt.normal_bits);
  h.coefficient_mode = rep.coefficients.mode;
  h.coefficient_bits = uint8_t(rep.coefficients.bits);
  h.ppm_order = uint8_t(rep.coefficients.ppm_order);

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
  CSRBF_RETURN_IF_ERROR(sized(&rep.coefficient_bytes, kTagCoefficients, *coef));
  CSRBF_RETURN_IF_ERROR(w.Finish());
  rep.file_bytes = out.size();
  rep.points = n;
  rep.sigma = h.sigma;
  rep.delta = h.delta;

  // 7. Quality of exactly what the decoder will rebuild.
  if (opt.measure_quality) {
    if (opt.progress) opt.progress("quality", kProgressQuality);
    t0 = Clock::now();
    CSRBF_ASSIGN_OR_RETURN(Implicit f, Implicit::Create(h.kernel, h.sigma, centers, decoded_lambda));
    // Kept input points became centers (up to quantization): the second PSNR
    // figure leaves them out (fit/implicit/include/csrbf/psnr.h).
    std::vector<uint8_t> is_center(positions.size(), 0);
    for (uint32_t i : kept) is_center[i] = 1;
    const double peak = psnr_peak > 0 ? psnr_peak : BoundingBoxDiagonal(positions);
    QualityReport q = MeasureQuality(f, positions, peak, is_center);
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
  const ScreenedInput in = ScreenInput(positions, normals, opt, &rep);
  const size_t n = in.positions.size();
  const bool count_given = opt.target_points > 0 || opt.target_ratio > 0 || opt.min_density;
  // EncodeOptions::default_points: the count when none is given.
  const uint32_t default_count =
      !count_given && opt.default_points > 0 && n > opt.default_points ? opt.default_points : 0;
  std::vector<uint32_t> kept;
  std::optional<Selection> s;  // its MPU surface also smooths the kept points
  if ((count_given || default_count > 0) && n > 1 && opt.target_points < n) {
    const uint64_t target =
        default_count      ? default_count
        : opt.target_points ? opt.target_points
        : opt.target_ratio > 0 ? uint64_t(std::ceil(opt.target_ratio * double(n)))
                               : 0;
    CSRBF_ASSIGN_OR_RETURN(s, PrepareSelection(in.positions, in.normals, opt, &rep,
                                               SelectionSize(opt, n, target)));
    if (opt.density_exponent < 0) {
      // EncodeOptions::density_exponent, automatic: each candidate cost
      // selected and encoded, the file with the higher PSNR (eq. 5, at the
      // input points) kept; ties to the paper's cost. The candidates are
      // compared on the interpolating fit (one cheap solve each); a
      // least-squares fit is then made for the winner alone, so its cost is
      // paid once (BENCHMARKS.md "Least-squares coefficients").
      // min_density (target 0) keeps fewer points than the input too.
      const auto t_candidates = Clock::now();
      const bool refit =
          ResolvedFit(opt, std::min<uint64_t>(target, n), n) == FitMethod::kLeastSquares;
      std::optional<Bytes> best;
      EncodeReport best_rep;
      std::vector<uint32_t> best_kept;
      constexpr size_t kCandidates = std::size(kCandidateDensityExponents);
      for (size_t c = 0; c < kCandidates; ++c) {
        const double e = kCandidateDensityExponents[c];
        EncodeOptions o = opt;
        o.density_exponent = e;
        o.measure_quality = true;
        o.fit = FitMethod::kInterpolate;
        if (opt.progress) {
          // The stages keep their order and each starts once: the earlier
          // candidates' whole encodes and the last one's subsampling are
          // reported as "subsampling", candidate c in the c-th share of its
          // part of the bar; the last candidate's later stages as they come
          // (with a refit, the refit's stages instead).
          o.progress = [&opt, c, refit](const char* stage, double f) {
            const bool last = c + 1 == kCandidates && !refit;
            if (last && f >= kProgressGeometry) {
              opt.progress(stage, f);
              return;
            }
            const double end = last ? kProgressGeometry : 1.0;
            const double within =
                std::clamp((f - kProgressSubsampling) / (end - kProgressSubsampling), 0.0, 1.0);
            opt.progress("subsampling", kProgressSubsampling +
                                            (kProgressGeometry - kProgressSubsampling) *
                                                (double(c) + within) / double(kCandidates));
          };
        }
        EncodeReport r = rep;
        CSRBF_ASSIGN_OR_RETURN(std::vector<uint32_t> k, SelectPoints(*s, o, default_count, &r));
        // The subsampler's cache served the candidates; its memory goes back.
        if (c + 1 == kCandidates) s->subsample_cache.reset();
        CSRBF_ASSIGN_OR_RETURN(Bytes file,
                               EncodeKept(in.positions, in.normals, k, o, &r, &*s, in.psnr_peak));
        r.density_exponent = e;
        if (!best || r.psnr_db > best_rep.psnr_db) {
          best = std::move(file);
          best_rep = r;
          best_kept = std::move(k);
        }
      }
      if (refit) {
        EncodeOptions o = opt;
        o.density_exponent = best_rep.density_exponent;
        o.measure_quality = true;
        CSRBF_ASSIGN_OR_RETURN(*best, EncodeKept(in.positions, in.normals, best_kept, o,
                                                 &best_rep, &*s, in.psnr_peak));
      }
      rep = best_rep;
      rep.t_candidates = Since(t_candidates);
      if (!opt.measure_quality) {
        rep.psnr_db = rep.psnr_between_centers_db = 0;
        rep.holes = 0;
      }
      if (default_count > 0 && rep.stop_reason == "target") rep.stop_reason = "default";
      rep.input_points = uint32_t(positions.size());
      MeasureExactQuality(*best, in, positions.size(), opt, &rep);
      rep.t_total = Since(t_start);
      if (opt.progress) opt.progress("done", 1.0);
      if (report_out) *report_out = rep;
      return std::move(*best);
    }
    s->subsample_cache.reset();  // one subsampling: nothing to share
    CSRBF_ASSIGN_OR_RETURN(kept, SelectPoints(*s, opt, default_count, &rep));
    rep.density_exponent = opt.density_exponent;
    if (default_count > 0 && rep.stop_reason == "target") rep.stop_reason = "default";
  } else {
    // Every point kept: nothing to gain from smoothing (the input is the data).
    kept.resize(n);
    std::iota(kept.begin(), kept.end(), 0u);
    rep.stop_reason = "all-points";
  }
  CSRBF_ASSIGN_OR_RETURN(Bytes out, EncodeKept(in.positions, in.normals, kept, opt, &rep,
                                               s ? &*s : nullptr, in.psnr_peak));
  rep.input_points = uint32_t(positions.size());
  MeasureExactQuality(out, in, positions.size(), opt, &rep);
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
