#include "tools/common/exact_report.h"

#include <string>

namespace csrbf::tools {
namespace {

void Direction(JsonWriter& j, const std::string& prefix, const DistanceStats& s) {
  j.Field(prefix + "_psnr_db", s.psnr_db);
  j.Field(prefix + "_rms_psnr_db", s.rms_psnr_db);
  j.Field(prefix + "_rms", s.rms);
  j.Field(prefix + "_mean", s.mean);
  j.Field(prefix + "_p99", s.p99);
  j.Field(prefix + "_max", s.max);
}

void Line(FILE* out, const char* indent, const char* what, const DistanceStats& s) {
  std::fprintf(out, "%s  %-9s PSNR %6.2f dB from the mean, %6.2f dB from the RMS; "
               "distance RMS %.3g, mean %.3g, p99 %.3g, max %.3g\n",
               indent, what, s.psnr_db, s.rms_psnr_db, s.rms, s.mean, s.p99, s.max);
}

}  // namespace

void WriteExactErrorJson(JsonWriter& j, const ExactErrorReport& r) {
  Direction(j, "exact_forward", r.forward);
  j.Field("exact_forward_points", r.forward_points);
  j.Field("exact_unreachable_points", r.forward_unreachable);
  j.Field("exact_forward_penalty_psnr_db", r.forward_with_penalty.psnr_db);
  j.Field("exact_forward_penalty_rms_psnr_db", r.forward_with_penalty.rms_psnr_db);
  j.Field("exact_forward_mesh_only_points", r.forward_mesh_only);
  j.Field("exact_forward_mesh_psnr_db", r.forward_mesh.psnr_db);
  j.Field("exact_forward_mesh_rms_psnr_db", r.forward_mesh.rms_psnr_db);
  Direction(j, "exact_reverse", r.reverse);
  j.Field("exact_reverse_samples", r.reverse.count);
  j.Field("exact_reverse_unprojected", r.reverse_unprojected);
  j.Field("exact_reverse_reference", r.reverse_reference);
  j.Field("exact_symmetric_rms", r.symmetric_rms);
  j.Field("exact_symmetric_psnr_db", r.symmetric_psnr_db);
  j.Field("hausdorff", r.hausdorff);
  j.Field("exact_peak", r.peak);
  j.Field("exact_mesh_resolution", r.mesh_resolution);
  j.Field("exact_mesh_triangles", r.mesh_triangles);
  j.Field("exact_mesh_min_support_weight", r.mesh_min_support_weight);
  j.Field("exact_mesh_coverage_radius", r.mesh_coverage_radius);
  j.Field("exact_center_tests", r.center_tests);
  j.Field("exact_center_test_limit", r.max_center_tests);
}

void PrintExactError(FILE* out, const ExactErrorReport& r, const char* indent) {
  std::fprintf(out,
               "%sexact distances (mesh of the zero set at resolution %d, support weight >= %g, "
               "%llu triangles):\n",
               indent, r.mesh_resolution, r.mesh_min_support_weight,
               (unsigned long long)r.mesh_triangles);
  Line(out, indent, "forward", r.forward);
  std::fprintf(out, "%s            %llu of %llu input points to the surface; %llu unreachable",
               indent, (unsigned long long)r.forward_points, (unsigned long long)r.input_points,
               (unsigned long long)r.forward_unreachable);
  if (r.forward_unreachable)
    std::fprintf(out, " (at the diagonal: %.2f dB)", r.forward_with_penalty.psnr_db);
  std::fprintf(out, "\n");
  Line(out, indent, "reverse", r.reverse);
  std::fprintf(out, "%s            %llu area-uniform samples of the surface to the input %s\n",
               indent, (unsigned long long)r.reverse.count,
               std::string(r.reverse_reference) == "mesh" ? "mesh" : "points");
  std::fprintf(out, "%s  symmetric PSNR %6.2f dB (the worse RMS); Hausdorff distance %.3g\n", indent,
               r.symmetric_psnr_db, r.hausdorff);
}

}  // namespace csrbf::tools
