// spec §8: POSN stream decoding entry point, argument validation, dispatch.
#include <algorithm>
#include <string>

#include "codec/geom/position_schemes.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Result<std::vector<Cell>> DecodePositionsUnguarded(PositionScheme s, int bits, uint32_t count,
                                          ByteView payload, uint64_t payload_offset) {
  CSRBF_RETURN_IF_ERROR(geom::CheckPositionBits(bits));
  if (count < 1 || count > kSpecMaxPoints) {
    return Status(ErrorCode::kInvalidArgument, "DecodePositions: count not in 1..2^24");
  }
  if (3 * bits < 32 && count > (1u << (3 * bits))) {
    return Status(ErrorCode::kCorrupt, "POSN: more points than grid cells", payload_offset);
  }
  CSRBF_RETURN_IF_ERROR(geom::CheckMinimumPayload(payload, count, payload_offset, "POSN"));
  RangeDecoder dec(payload, payload_offset, "POSN payload");
  std::vector<Cell> cells;
  Status st;
  if (s == PositionScheme::kPaper) {
    st = geom::DecodePaperPositions(bits, count, dec, &cells);
  } else if (s == PositionScheme::kSet) {
    st = geom::DecodeSetPositions(bits, count, dec, &cells);
  } else {
    return Status(ErrorCode::kUnsupportedFeature, "POSN: unknown position scheme", payload_offset);
  }
  // A coder error (with its offset) explains a structural one, so it wins.
  CSRBF_RETURN_IF_ERROR(dec.status());
  if (!st.ok()) return Status(st.code(), st.message(), payload_offset);
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  if (s == PositionScheme::kPaper) {
    // spec §8.2: the cells of a stream are distinct.
    std::vector<Cell> sorted = cells;
    std::sort(sorted.begin(), sorted.end(), MortonLess);
    for (size_t k = 1; k < sorted.size(); ++k) {
      if (sorted[k] == sorted[k - 1]) {
        return Status(ErrorCode::kCorrupt, "POSN: two points in one cell", payload_offset);
      }
    }
  }
  return cells;
}

}  // namespace

Result<std::vector<Cell>> DecodePositions(PositionScheme s, int bits, uint32_t count,
                                          ByteView payload, uint64_t payload_offset) {
  return GuardApi("DecodePositions", [&] { return DecodePositionsUnguarded(s, bits, count, payload, payload_offset); });
}

}  // namespace csrbf
