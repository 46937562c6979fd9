// How the tools show the exact error (csrbf/exact_error.h): the --json keys
// (shared by csrbf-info and csrbf-enc, only ever added, never renamed) and
// the text lines beside the paper's figure.
#ifndef CSRBF_TOOLS_EXACT_REPORT_H_
#define CSRBF_TOOLS_EXACT_REPORT_H_

#include <cstdio>

#include "csrbf/exact_error.h"
#include "tools/common/json_writer.h"

namespace csrbf::tools {

// exact_forward_psnr_db (from the mean, as the paper's eq. 5),
// exact_forward_rms_psnr_db, exact_forward_{rms,mean,p99,max},
// exact_forward_points, exact_unreachable_points,
// exact_forward_penalty_{psnr_db,rms_psnr_db}, exact_forward_mesh_only_points,
// exact_forward_mesh_{psnr_db,rms_psnr_db} (raw distances to the extracted
// mesh), exact_reverse_* likewise, exact_reverse_samples,
// exact_reverse_unprojected, exact_reverse_reference, exact_symmetric_rms,
// exact_symmetric_psnr_db, hausdorff, exact_peak, exact_mesh_resolution,
// exact_mesh_triangles, exact_center_tests and exact_center_test_limit (the
// evaluation work and its limit, ExactErrorOptions::max_center_tests).
void WriteExactErrorJson(JsonWriter& j, const ExactErrorReport& r);

// A few indented lines: each direction's PSNR (mean and RMS based) and
// distances, the symmetric figure, Hausdorff, and the counts.
void PrintExactError(FILE* out, const ExactErrorReport& r, const char* indent);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_EXACT_REPORT_H_
