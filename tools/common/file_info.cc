#include "tools/common/file_info.h"

#include <string>

#include "csrbf/point_queries.h"
#include "csrbf/support_size.h"
#include "tools/common/report_fields.h"

namespace csrbf::tools {

DistinctPoints DistinctDecodedPoints(const DecodedFile& f) {
  DistinctPoints d;
  const std::vector<uint32_t> keep = UniquePointIndices(f.positions);
  d.coincident = f.positions.size() - keep.size();
  d.positions.reserve(keep.size());
  d.normals.reserve(keep.size());
  for (uint32_t i : keep) {
    d.positions.push_back(f.positions[i]);
    d.normals.push_back(f.normals[i]);
  }
  return d;
}

double DecodedRecommendedSupport(const DecodedFile& f, const DistinctPoints& distinct) {
  if (distinct.coincident) return 0.0;
  auto rec = RecommendedSupportSize(f.positions);
  return rec.ok() ? *rec : 0.0;
}

void WriteFileInfoFields(JsonWriter& j, const DecodedFile& f, const ContainerSummary& listing) {
  const Header& h = f.header;
  const double n = h.point_count;
  const double rec = DecodedRecommendedSupport(f, DistinctDecodedPoints(f));
  WriteHeaderSummary(j, h, f.format_minor);
  j.Field("recommended_support", rec);
  j.Field("beta", rec > 0 ? h.sigma / rec : 0.0);
  WriteHeaderCoding(j, h);
  j.Field("file_bytes", f.file_bytes);
  j.Field("bits_per_point", 8.0 * double(f.file_bytes) / n);
  j.Field("chunks", uint64_t(listing.chunks.size()));
  StreamTotals streams;
  for (const ChunkInfo& c : listing.chunks) streams.Add(c.tag, c.payload_bytes, c.crc_ok);
  streams.Write(j, h.point_count);
}

}  // namespace csrbf::tools
