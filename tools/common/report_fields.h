// Fields the JSON reports share: `csrbf-info --json` and the WebAssembly
// module's info object (wasm/decoder_session.cc) describe a file's header and
// streams under the same keys, written here once.
#ifndef CSRBF_TOOLS_REPORT_FIELDS_H_
#define CSRBF_TOOLS_REPORT_FIELDS_H_

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "csrbf/container.h"
#include "csrbf/header.h"
#include "tools/common/json_writer.h"

namespace csrbf::tools {

// The name of a chunk's stream under "streams": "header", "positions",
// "normals", "halvings", "coefficients", "meta", or nullptr for a tag of
// none of them (DONE; an optional chunk of an unknown tag, which
// StreamTotals counts under "other").
inline const char* StreamKey(ChunkTag t) {
  if (t == kTagPositions) return "positions";
  if (t == kTagNormals) return "normals";
  if (t == kTagHalvings) return "halvings";
  if (t == kTagCoefficients) return "coefficients";
  if (t == kTagHead) return "header";
  if (t == kTagMeta) return "meta";
  return nullptr;
}

// "set" | "paper" and "predicted" | "octahedral" | "paper".
inline const char* PositionSchemeName(PositionScheme s) {
  return s == PositionScheme::kSet ? "set" : "paper";
}
inline const char* NormalSchemeName(NormalScheme s) {
  return s == NormalScheme::kPaper        ? "paper"
         : s == NormalScheme::kOctahedral ? "octahedral"
                                          : "predicted";
}

// format_version, kernel, points, centers, sigma, delta.
inline void WriteHeaderSummary(JsonWriter& j, const Header& h, uint16_t format_minor) {
  j.Field("format_version", std::to_string(kFormatMajor) + "." + std::to_string(format_minor));
  j.Field("kernel", KernelName(h.kernel));
  j.Field("points", h.point_count);
  j.Field("centers", h.center_count);
  j.Field("sigma", h.sigma);
  j.Field("delta", h.delta);
}

// position_bits, normal_bits, position_scheme, normal_scheme,
// coefficient_mode, coefficient_bits, ppm_order, offsurface_rule, bbox_min,
// bbox_extent.
inline void WriteHeaderCoding(JsonWriter& j, const Header& h) {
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
}

// The "streams" object: one entry per kind of chunk in the order of first
// appearance, summed over repeated chunks (meta, or optional chunks of
// unknown tags under "other"), so that nothing the file holds is left out
// and no key repeats. DONE, which holds nothing, is not listed.
class StreamTotals {
 public:
  void Add(ChunkTag tag, uint64_t payload_bytes, bool crc_ok) {
    if (tag == kTagDone) return;
    const char* known = StreamKey(tag);
    const std::string key = known ? known : "other";
    auto it = std::find_if(kinds_.begin(), kinds_.end(), [&key](const Kind& k) { return k.key == key; });
    if (it == kinds_.end()) it = kinds_.insert(kinds_.end(), Kind{key});
    it->bytes += payload_bytes;
    it->chunks += 1;
    it->crc_ok = it->crc_ok && crc_ok;
  }

  // bytes, bits_per_point (0 for a file without points: JSON has no
  // infinity), crc_ok and chunks of each kind.
  void Write(JsonWriter& j, uint32_t point_count) const {
    j.BeginObject("streams");
    for (const Kind& k : kinds_) {
      j.BeginObject(k.key);
      j.Field("bytes", k.bytes);
      j.Field("bits_per_point", point_count ? 8.0 * double(k.bytes) / point_count : 0.0);
      j.Field("crc_ok", k.crc_ok);
      j.Field("chunks", k.chunks);
      j.EndObject();
    }
    j.EndObject();
  }

 private:
  struct Kind {
    std::string key;
    uint64_t bytes = 0, chunks = 0;
    bool crc_ok = true;
  };
  std::vector<Kind> kinds_;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_REPORT_FIELDS_H_
