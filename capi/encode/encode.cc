// csrbf_encode (csrbf.h, "ENCODING"): the C arrays in, csrbf::Encode or
// csrbf::EncodeToTarget, a malloc'd copy of the file out.
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "capi/capi_internal.h"
#include "capi/encode/encode_internal.h"
#include "csrbf/encoder.h"
#include "csrbf/limits.h"

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

namespace {

static_assert(sizeof(csrbf_encode_report) == csrbf::capi::kEncodeReportSizeV1,
              "csrbf_encode_report: keep kEncodeReportSizeV1 and append");

std::vector<csrbf::Vec3> ToVec3(const double* xyz, size_t count) {
  std::vector<csrbf::Vec3> v(count);
  for (size_t i = 0; i < count; ++i) v[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return v;
}

csrbf_encode_report ToReport(const csrbf::EncodeReport& r, double seconds) {
  csrbf_encode_report c{};
  c.input_points = r.input_points;
  c.kept_points = r.kept_points;
  c.merged_points = r.merged_points;
  c.points = r.points;
  c.halved_offsurface = r.halved_offsurface;
  c.file_bytes = r.file_bytes;
  c.position_bytes = r.position_bytes;
  c.normal_bytes = r.normal_bytes;
  c.halving_bytes = r.halving_bytes;
  c.coefficient_bytes = r.coefficient_bytes;
  c.sigma = r.sigma;
  c.delta = r.delta;
  c.psnr_db = r.psnr_db;
  c.psnr_between_centers_db = r.psnr_between_centers_db;
  c.seconds = seconds;
  return c;
}

}  // namespace

extern "C" {

csrbf_status csrbf_encode(const double* positions, const double* normals, size_t count,
                          const csrbf_encode_options* options, uint8_t** out_data, size_t* out_size,
                          csrbf_encode_report* report) {
  if (out_data) *out_data = nullptr;
  if (out_size) *out_size = 0;
  return Guarded([&] {
    if (!positions || !normals) return InvalidArgument("positions or normals is NULL");
    if (!out_data || !out_size) return InvalidArgument("out_data or out_size is NULL");
    if (count == 0) return InvalidArgument("count is 0: there are no points to encode");
    if (report) {
      CSRBF_RETURN_IF_ERROR(
          csrbf::capi::CheckSized(report, csrbf::capi::kEncodeReportSizeV1, "report"));
    }
    if (count > csrbf::kSpecMaxPoints) {  // said before copying the input
      return csrbf::Status(csrbf::ErrorCode::kLimitExceeded,
                           std::to_string(count) + " points exceed the format maximum 2^24");
    }
    const std::vector<csrbf::Vec3> p = ToVec3(positions, count), n = ToVec3(normals, count);
    static const csrbf_encode_options kDefault;
    const csrbf_encode_options& o = options ? *options : kDefault;
    const auto t0 = std::chrono::steady_clock::now();
    csrbf::EncodeReport rep;
    csrbf::Result<csrbf::Bytes> file =
        o.target_psnr_db > 0 || o.target_bytes > 0
            ? csrbf::EncodeToTarget(p, n, o.options, o.target_psnr_db, o.target_bytes, &rep,
                                    nullptr)
            : csrbf::Encode(p, n, o.options, &rep);
    if (!file.ok()) return file.status();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // malloc(0) may return NULL; a file is never empty anyway.
    void* buffer = std::malloc(file->size());
    if (!buffer) return csrbf::Status(csrbf::ErrorCode::kOutOfMemory, "out of memory");
    std::memcpy(buffer, file->data(), file->size());
    if (report) {
      csrbf::Status s = csrbf::capi::CopySized(ToReport(rep, seconds),
                                               csrbf::capi::kEncodeReportSizeV1, report, "report");
      if (!s.ok()) {
        std::free(buffer);
        return s;
      }
    }
    *out_data = static_cast<uint8_t*>(buffer);
    *out_size = file->size();
    return csrbf::Status::Ok();
  });
}

void csrbf_free(void* buffer) { std::free(buffer); }

}  // extern "C"
