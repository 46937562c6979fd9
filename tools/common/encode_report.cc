#include "tools/common/encode_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "csrbf/container.h"
#include "tools/common/exact_report.h"
#include "tools/common/json_writer.h"

namespace csrbf::tools {

std::string EncodeReportJson(const EncodeReport& r, const EncodeOptions& opt) {
  JsonWriter j;
  j.Field("format_version", std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor));
  j.Field("kernel", KernelName(opt.kernel));
  j.Field("input_points", r.input_points);
  j.Field("outliers", r.outliers);
  j.Field("outliers_removed", r.outliers_removed);
  j.Field("outlier_distance", r.outlier_distance);
  j.Field("normal_orientation", r.normal_orientation);
  j.Field("normals_inverted", r.normals_inverted);
  j.Field("normals_flipped", r.normals_flipped);
  j.Field("selection_points", r.selection_points);
  j.Field("kept_points", r.kept_points);
  j.Field("merged_points", r.merged_points);
  j.Field("smoothed_points", r.smoothed_points);
  j.Field("points", r.points);
  j.Field("centers", 2 * r.points);
  j.Field("stop_reason", r.stop_reason);
  j.Field("sigma", r.sigma);
  j.Field("sigma_subsample", r.sigma_subsample);
  if (r.density_exponent >= 0) j.Field("density_exponent", r.density_exponent);
  j.Field("delta", r.delta);
  j.Field("halved_offsurface_points", r.halved_offsurface);
  j.Field("position_bits", opt.position_bits);
  j.Field("normal_bits", opt.normal_bits);
  j.Field("coefficient_mode", CoefficientModeName(r.coefficients.mode));
  j.Field("coefficient_bits", r.coefficients.bits);
  if (r.coefficients.mode == CoefficientMode::kPredicted) {
    j.Field("prediction_pairs", r.prediction_pairs);
  }
  if (!r.coefficient_fallback.empty()) j.Field("coefficient_fallback", r.coefficient_fallback);
  j.Field("file_bytes", r.file_bytes);
  j.Field("bits_per_point", r.points ? 8.0 * r.file_bytes / r.points : 0.0);
  j.BeginObject("streams");
  auto stream = [&](const char* name, uint64_t bytes) {
    j.BeginObject(name);
    j.Field("bytes", bytes);
    j.Field("bits_per_point", r.points ? 8.0 * bytes / r.points : 0.0);
    j.EndObject();
  };
  stream("positions", r.position_bytes);
  stream("normals", r.normal_bytes);
  if (r.halving_bytes) stream("halvings", r.halving_bytes);
  stream("coefficients", r.coefficient_bytes);
  j.EndObject();
  if (opt.measure_quality) {
    j.Field("psnr_db", r.psnr_db);
    j.Field("psnr_between_centers_db", r.psnr_between_centers_db);
    j.Field("holes", r.holes);
  }
  if (r.exact_measured) {
    WriteExactErrorJson(j, r.exact);
  } else if (!r.exact_error_status.empty()) {
    j.Field("exact_error_status", r.exact_error_status);
  }
  j.Field("fit_relative_residual", r.fit_relative_residual);
  j.Field("solver", r.solver);
  j.Field("fit", std::string(FitMethodName(r.fit)));
  if (r.fit == FitMethod::kLeastSquares) {
    j.Field("least_squares_points", r.least_squares_points);
    j.Field("least_squares_iterations", r.least_squares_iterations);
    j.Field("least_squares_relative_residual", r.least_squares_relative_residual);
  }
  j.BeginObject("seconds");
  j.Field("screening", r.t_screening);
  j.Field("curvature", r.t_curvature);
  j.Field("subsample", r.t_subsample);
  j.Field("geometry", r.t_geometry);
  j.Field("fit", r.t_fit);
  j.Field("coefficients", r.t_coefficients);
  j.Field("quality", r.t_quality);
  if (opt.measure_exact_error) j.Field("exact", r.t_exact);
  if (r.t_candidates > 0) j.Field("subsampling_candidates", r.t_candidates);
  j.Field("total", r.t_total);
  j.EndObject();
  return j.Finish();
}

void PrintEncodeSummary(FILE* out, const EncodeReport& r, const std::string& output, bool verbose) {
  const double n = r.points ? r.points : 1;
  std::fprintf(out, "%s: %u of %u points (%s), %llu bytes, %.2f bits/point, PSNR %.2f dB\n",
               output == "-" ? "stdout" : output.c_str(), r.points, r.input_points,
               r.stop_reason.c_str(), (unsigned long long)r.file_bytes, 8.0 * r.file_bytes / n,
               r.psnr_db);
  std::fprintf(out, "  positions %.2f, normals %.2f, coefficients %.2f bits/point",
               8.0 * r.position_bytes / n, 8.0 * r.normal_bytes / n, 8.0 * r.coefficient_bytes / n);
  if (r.halving_bytes) std::fprintf(out, ", halvings %.2f", 8.0 * r.halving_bytes / n);
  std::fprintf(out, "\n");
  if (r.exact_measured) {
    std::fprintf(out, "  exact forward PSNR %.2f dB (mean), %.2f dB (RMS); reverse %.2f / %.2f dB; "
                 "symmetric %.2f dB; Hausdorff %.3g\n",
                 r.exact.forward.psnr_db, r.exact.forward.rms_psnr_db, r.exact.reverse.psnr_db,
                 r.exact.reverse.rms_psnr_db, r.exact.symmetric_psnr_db, r.exact.hausdorff);
  } else if (!r.exact_error_status.empty()) {
    std::fprintf(out, "  exact error not measured: %s\n", r.exact_error_status.c_str());
  }
  if (r.stop_reason == "default")
    std::fprintf(out, "  no count was given: the default keeps at most %u points "
                      "(--points N or --ratio R to choose)\n",
                 r.kept_points);
  if (!r.coefficient_fallback.empty())
    std::fprintf(out, "  coefficients stored as %s:%d instead of predicted: %s\n",
                 CoefficientModeName(r.coefficients.mode).data(), r.coefficients.bits,
                 r.coefficient_fallback.c_str());
  if (r.merged_points)
    std::fprintf(out, "  %u points shared a quantization cell with another and were merged\n",
                 r.merged_points);
  if (r.holes)
    std::fprintf(out, "  warning: %llu input points have no center within sigma (holes)\n",
                 (unsigned long long)r.holes);
  if (verbose) {
    std::fprintf(out, "  PSNR between centers %.2f dB; sigma %.6g, delta %.6g; solver %s, residual %.2g\n",
                 r.psnr_between_centers_db, r.sigma, r.delta, r.solver.c_str(), r.fit_relative_residual);
    if (r.fit == FitMethod::kLeastSquares)
      std::fprintf(out, "  least squares over %u input points: %d iterations, residual %.2g\n",
                   r.least_squares_points, r.least_squares_iterations,
                   r.least_squares_relative_residual);
    std::fprintf(out,
                 "  seconds: screening %.3f, curvature %.3f, subsample %.3f, geometry %.3f, "
                 "fit %.3f, coefficients %.3f, quality %.3f, exact %.3f, total %.3f\n",
                 r.t_screening, r.t_curvature, r.t_subsample, r.t_geometry, r.t_fit,
                 r.t_coefficients, r.t_quality, r.t_exact, r.t_total);
  }
}

std::vector<std::string> ScreeningWarnings(const EncodeReport& r) {
  std::vector<std::string> w;
  char m[320];
  if (r.outliers > 0 && r.outliers_removed) {
    std::snprintf(m, sizeof m,
                  "removed %u gross outlier%s (far outside the rest of the data and not "
                  "connected to it, the farthest %.3g beyond it); --keep-outliers keeps them",
                  r.outliers, r.outliers == 1 ? "" : "s", r.outlier_distance);
    w.push_back(m);
  } else if (r.outliers > 0) {
    std::snprintf(m, sizeof m,
                  "kept %u gross outlier%s (--keep-outliers), the farthest %.3g beyond the data: "
                  "they set the bounding box and the quantization grid, so the model loses "
                  "its detail",
                  r.outliers, r.outliers == 1 ? "" : "s", r.outlier_distance);
    w.push_back(m);
  }
  if (r.normals_flipped) {
    std::snprintf(m, sizeof m,
                  "the normals point inward (orientation score %.2f); flipped them so that the "
                  "surface faces out; --keep-normals encodes them as given",
                  r.normal_orientation);
    w.push_back(m);
  } else if (r.normals_inverted) {
    std::snprintf(m, sizeof m,
                  "the normals point inward (orientation score %.2f) and were kept as given "
                  "(--keep-normals): the surface is inside out",
                  r.normal_orientation);
    w.push_back(m);
  }
  return w;
}

Progress::Mode Progress::ModeFor(bool quiet, bool verbose, bool terminal) {
  if (quiet) return Mode::kOff;
  if (verbose) return Mode::kLines;
  return terminal ? Mode::kBar : Mode::kOff;
}

std::function<void(const char*, double)> Progress::Callback() {
  if (mode_ == Mode::kOff) return nullptr;
  start_ = std::chrono::steady_clock::now();
  return [this](const char* stage, double fraction) {
    if (mode_ == Mode::kLines) {
      // One line per stage, when it starts, whatever is behind stderr.
      if (stage_ == stage) return;
      stage_ = stage;
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(stderr, "%s: [%6.1f s] %s\n", tool_, t, stage);
      std::fflush(stderr);
      return;
    }
    const int width = 30;
    int filled = int(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
    std::fprintf(stderr, "\r[%.*s%*s] %3d%% %-24s", filled, "==============================",
                 width - filled, "", int(std::lround(fraction * 100)), stage);
    std::fflush(stderr);
    drawn_ = true;
  };
}

void Progress::Clear() {
  if (drawn_) std::fprintf(stderr, "\r%*s\r", 64, "");
  drawn_ = false;
}

}  // namespace csrbf::tools
