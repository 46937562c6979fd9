#include "tools/common/file_info.h"

#include <string>

#include "csrbf/support_size.h"

namespace csrbf::tools {
namespace {

const char* StreamKey(ChunkTag t) {
  if (t == kTagPositions) return "positions";
  if (t == kTagNormals) return "normals";
  if (t == kTagHalvings) return "halvings";
  if (t == kTagCoefficients) return "coefficients";
  if (t == kTagHead) return "header";
  if (t == kTagMeta) return "meta";
  return nullptr;
}

}  // namespace

std::string_view PositionSchemeName(PositionScheme s) {
  return s == PositionScheme::kSet ? "set" : "paper";
}

std::string_view NormalSchemeName(NormalScheme s) {
  return s == NormalScheme::kPaper        ? "paper"
         : s == NormalScheme::kOctahedral ? "octahedral"
                                          : "predicted";
}

double DecodedRecommendedSupport(const DecodedFile& f) {
  auto rec = RecommendedSupportSize(f.positions);
  return rec.ok() ? *rec : 0.0;
}

void WriteFileInfoFields(JsonWriter& j, const DecodedFile& f, const ContainerSummary& listing) {
  const Header& h = f.header;
  const double n = h.point_count;
  const double rec = DecodedRecommendedSupport(f);
  j.Field("format_version", std::to_string(kFormatMajor) + "." + std::to_string(f.format_minor));
  j.Field("kernel", KernelName(h.kernel));
  j.Field("points", h.point_count);
  j.Field("centers", h.center_count);
  j.Field("sigma", h.sigma);
  j.Field("delta", h.delta);
  j.Field("recommended_support", rec);
  j.Field("beta", rec > 0 ? h.sigma / rec : 0.0);
  j.Field("position_bits", int(h.position_bits));
  j.Field("normal_bits", int(h.normal_bits));
  j.Field("position_scheme", PositionSchemeName(h.position_scheme));
  j.Field("normal_scheme", NormalSchemeName(h.normal_scheme));
  j.Field("coefficient_mode", CoefficientModeName(h.coefficient_mode));
  j.Field("coefficient_bits", int(h.coefficient_bits));
  j.Field("ppm_order", int(h.ppm_order));
  j.Field("offsurface_rule", h.offsurface_rule == OffSurfaceRule::kUniform ? "uniform" : "halvings");
  j.Array("bbox_min", h.bbox_min.x, h.bbox_min.y, h.bbox_min.z);
  j.Array("bbox_extent", h.bbox_extent.x, h.bbox_extent.y, h.bbox_extent.z);
  j.Field("file_bytes", f.file_bytes);
  j.Field("bits_per_point", 8.0 * double(f.file_bytes) / n);
  j.BeginObject("streams");
  for (const ChunkInfo& c : listing.chunks) {
    const char* key = StreamKey(c.tag);
    if (!key) continue;
    j.BeginObject(key);
    j.Field("bytes", uint64_t(c.payload_bytes));
    j.Field("bits_per_point", 8.0 * c.payload_bytes / n);
    j.Field("crc_ok", c.crc_ok);
    j.EndObject();
  }
  j.EndObject();
}

}  // namespace csrbf::tools
