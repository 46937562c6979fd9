#include "tools/common/file_info.h"

#include <algorithm>
#include <string>
#include <utility>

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
  // One object per kind, in the order of first appearance: a kind that
  // repeats (meta, or optional chunks under "other") is summed, so nothing
  // the file holds is left out and no key repeats.
  struct Kind {
    std::string key;
    uint64_t bytes = 0, count = 0;
    bool crc_ok = true;
  };
  std::vector<Kind> kinds;
  for (const ChunkInfo& c : listing.chunks) {
    if (c.tag == kTagDone) continue;
    const char* known = StreamKey(c.tag);
    const std::string key = known ? known : "other";
    auto it = std::find_if(kinds.begin(), kinds.end(), [&key](const Kind& k) { return k.key == key; });
    if (it == kinds.end()) it = kinds.insert(kinds.end(), Kind{key});
    it->bytes += c.payload_bytes;
    it->count += 1;
    it->crc_ok = it->crc_ok && c.crc_ok;
  }
  j.BeginObject("streams");
  for (const Kind& k : kinds) {
    j.BeginObject(k.key);
    j.Field("bytes", k.bytes);
    j.Field("bits_per_point", 8.0 * double(k.bytes) / n);
    j.Field("crc_ok", k.crc_ok);
    j.Field("chunks", k.count);
    j.EndObject();
  }
  j.EndObject();
}

}  // namespace csrbf::tools
