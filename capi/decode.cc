// One-shot decoding, decode options and the decoded-file accessors of the C
// API (csrbf.h, "DECODING").
#include <string>

#include "capi/capi_internal.h"
#include "csrbf/container.h"
#include "csrbf/decoder.h"
#include "csrbf/limits.h"

namespace csrbf::capi {

static_assert(sizeof(csrbf_header) == kHeaderSizeV1, "csrbf_header: keep kHeaderSizeV1 and append");

Status CopyHeader(const Header& h, uint16_t format_minor, csrbf_header* out) {
  csrbf_header c{};
  c.format_major = kFormatMajor;  // a file of any other major version fails to decode
  c.format_minor = format_minor;
  c.required_features = h.required_features;
  c.optional_features = h.optional_features;
  c.point_count = h.point_count;
  c.center_count = h.center_count;
  c.kernel = int32_t(h.kernel);
  c.position_scheme = int32_t(h.position_scheme);
  c.position_bits = h.position_bits;
  c.normal_scheme = int32_t(h.normal_scheme);
  c.normal_bits = h.normal_bits;
  c.coefficient_mode = int32_t(h.coefficient_mode);
  c.coefficient_bits = h.coefficient_bits;
  c.ppm_order = h.ppm_order;
  c.offsurface_rule = int32_t(h.offsurface_rule);
  c.sigma = h.sigma;
  c.delta = h.delta;
  for (int a = 0; a < 3; ++a) {
    c.bbox_min[a] = h.bbox_min[a];
    c.bbox_extent[a] = h.bbox_extent[a];
  }
  return CopySized(c, kHeaderSizeV1, out, "header");
}

namespace {

const DecodeOptions& OptionsOrDefault(const csrbf_decode_options* o) {
  static const DecodeOptions kDefault;
  return o ? o->options : kDefault;
}

Status SetLimit(csrbf_decode_options* o, uint32_t value, uint32_t max, uint32_t Limits::*field,
                const char* name) {
  if (!o) return InvalidArgument("decode options is NULL");
  if (value < 1 || value > max) {
    return InvalidArgument(std::string(name) + " " + std::to_string(value) + " is not in 1.." +
                           std::to_string(max));
  }
  o->options.limits.*field = value;
  return Status::Ok();
}

}  // namespace
}  // namespace csrbf::capi

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

extern "C" {

csrbf_status csrbf_decode_options_create(csrbf_decode_options** out) {
  return csrbf::capi::CreateDefault(out);
}

csrbf_status csrbf_decode_options_set_max_points(csrbf_decode_options* options,
                                                 uint32_t max_points) {
  return Guarded([&] {
    return csrbf::capi::SetLimit(options, max_points, csrbf::kSpecMaxPoints,
                                 &csrbf::Limits::max_points, "max_points");
  });
}

csrbf_status csrbf_decode_options_set_max_chunk_payload(csrbf_decode_options* options,
                                                        uint32_t max_bytes) {
  return Guarded([&] {
    return csrbf::capi::SetLimit(options, max_bytes, csrbf::kSpecMaxChunkPayload,
                                 &csrbf::Limits::max_chunk_payload, "max_chunk_payload");
  });
}

void csrbf_decode_options_free(csrbf_decode_options* options) { delete options; }

csrbf_status csrbf_decode(const uint8_t* data, size_t size, const csrbf_decode_options* options,
                          csrbf_decoded** out) {
  if (out) *out = nullptr;
  return Guarded([&] {
    if (!out) return InvalidArgument("out is NULL");
    if (!data && size > 0) return InvalidArgument("data is NULL");
    auto file =
        csrbf::DecodeFile(csrbf::ByteView(data, size), csrbf::capi::OptionsOrDefault(options));
    if (!file.ok()) return file.status();
    *out = new csrbf_decoded{std::move(file).value()};
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_decoded_get_header(const csrbf_decoded* decoded, csrbf_header* header) {
  return Guarded([&] {
    if (!decoded) return InvalidArgument("decoded is NULL");
    return csrbf::capi::CopyHeader(decoded->file.header, decoded->file.format_minor, header);
  });
}

size_t csrbf_decoded_point_count(const csrbf_decoded* decoded) {
  return decoded ? decoded->file.positions.size() : 0;
}

size_t csrbf_decoded_center_count(const csrbf_decoded* decoded) {
  return decoded ? decoded->file.centers.size() : 0;
}

uint64_t csrbf_decoded_file_bytes(const csrbf_decoded* decoded) {
  return decoded ? decoded->file.file_bytes : 0;
}

const double* csrbf_decoded_positions(const csrbf_decoded* decoded) {
  return decoded ? reinterpret_cast<const double*>(decoded->file.positions.data()) : nullptr;
}

const double* csrbf_decoded_normals(const csrbf_decoded* decoded) {
  return decoded ? reinterpret_cast<const double*>(decoded->file.normals.data()) : nullptr;
}

const uint8_t* csrbf_decoded_halvings(const csrbf_decoded* decoded) {
  return decoded ? decoded->file.halvings.data() : nullptr;
}

const double* csrbf_decoded_centers(const csrbf_decoded* decoded) {
  return decoded ? reinterpret_cast<const double*>(decoded->file.centers.data()) : nullptr;
}

const float* csrbf_decoded_coefficients(const csrbf_decoded* decoded) {
  return decoded ? decoded->file.coefficients.data() : nullptr;
}

const char* csrbf_decoded_meta(const csrbf_decoded* decoded, size_t* size) {
  if (size) *size = decoded ? decoded->file.meta.size() : 0;
  return decoded ? decoded->file.meta.c_str() : nullptr;
}

void csrbf_decoded_free(csrbf_decoded* decoded) { delete decoded; }

}  // extern "C"
