#include "tools/common/file_info.h"

#include <string>

#include "csrbf/support_size.h"
#include "tools/common/report_fields.h"

namespace csrbf::tools {

double DecodedRecommendedSupport(const DecodedFile& f) {
  auto rec = RecommendedSupportSize(f.positions);
  return rec.ok() ? *rec : 0.0;
}

void WriteFileInfoFields(JsonWriter& j, const DecodedFile& f, const ContainerSummary& listing) {
  const Header& h = f.header;
  const double n = h.point_count;
  const double rec = DecodedRecommendedSupport(f);
  WriteHeaderSummary(j, h, f.format_minor);
  j.Field("recommended_support", rec);
  j.Field("beta", rec > 0 ? h.sigma / rec : 0.0);
  WriteHeaderCoding(j, h);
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
