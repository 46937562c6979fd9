#include "tools/common/encode_report.h"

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
  j.Field("kept_points", r.kept_points);
  j.Field("merged_points", r.merged_points);
  j.Field("smoothed_points", r.smoothed_points);
  j.Field("points", r.points);
  j.Field("centers", 2 * r.points);
  j.Field("stop_reason", r.stop_reason);
  j.Field("sigma", r.sigma);
  j.Field("sigma_subsample", r.sigma_subsample);
  j.Field("delta", r.delta);
  j.Field("halved_offsurface_points", r.halved_offsurface);
  j.Field("position_bits", opt.position_bits);
  j.Field("normal_bits", opt.normal_bits);
  j.Field("coefficient_mode", CoefficientModeName(opt.coefficients.mode));
  j.Field("coefficient_bits", opt.coefficients.bits);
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
  j.BeginObject("seconds");
  j.Field("curvature", r.t_curvature);
  j.Field("subsample", r.t_subsample);
  j.Field("geometry", r.t_geometry);
  j.Field("fit", r.t_fit);
  j.Field("coefficients", r.t_coefficients);
  j.Field("quality", r.t_quality);
  if (opt.measure_exact_error) j.Field("exact", r.t_exact);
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
  if (r.merged_points)
    std::fprintf(out, "  %u points shared a quantization cell with another and were merged\n",
                 r.merged_points);
  if (r.holes)
    std::fprintf(out, "  warning: %llu input points have no center within sigma (holes)\n",
                 (unsigned long long)r.holes);
  if (verbose) {
    std::fprintf(out, "  PSNR between centers %.2f dB; sigma %.6g, delta %.6g; solver %s, residual %.2g\n",
                 r.psnr_between_centers_db, r.sigma, r.delta, r.solver.c_str(), r.fit_relative_residual);
    std::fprintf(out,
                 "  seconds: curvature %.3f, subsample %.3f, geometry %.3f, fit %.3f, "
                 "coefficients %.3f, quality %.3f, exact %.3f, total %.3f\n",
                 r.t_curvature, r.t_subsample, r.t_geometry, r.t_fit, r.t_coefficients, r.t_quality,
                 r.t_exact, r.t_total);
  }
}

std::function<void(const char*, double)> Progress::Callback() {
  if (!enabled_) return nullptr;
  return [this](const char* stage, double fraction) {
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
