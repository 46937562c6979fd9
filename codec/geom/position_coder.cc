// spec §8: POSN stream entry points, argument validation, dispatch.
#include <algorithm>
#include <numeric>
#include <string>

#include "codec/geom/position_schemes.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Status CheckBits(int bits) {
  if (bits < kSpecMinPositionBits || bits > kSpecMaxPositionBits) {
    return Status(ErrorCode::kInvalidArgument,
                  "position bits " + std::to_string(bits) + " not in 1..24");
  }
  return Status::Ok();
}

Result<Bytes> EncodePositionsUnguarded(PositionScheme s, int bits, std::span<const Cell> cells,
                              std::vector<uint32_t>* order) {
  CSRBF_RETURN_IF_ERROR(CheckBits(bits));
  if (cells.empty() || cells.size() > kSpecMaxPoints) {
    return Status(ErrorCode::kInvalidArgument, "EncodePositions: need 1..2^24 cells");
  }
  const uint32_t limit = (1u << bits) - 1;
  for (const Cell& c : cells) {
    if (c.x > limit || c.y > limit || c.z > limit) {
      return Status(ErrorCode::kInvalidArgument, "EncodePositions: cell coordinate >= 2^bits");
    }
  }
  std::vector<uint32_t> perm(cells.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::sort(perm.begin(), perm.end(),
            [&](uint32_t a, uint32_t b) { return MortonLess(cells[a], cells[b]); });
  for (size_t k = 1; k < perm.size(); ++k) {
    if (cells[perm[k]] == cells[perm[k - 1]]) {
      return Status(ErrorCode::kInvalidArgument,
                    "EncodePositions: cells " + std::to_string(perm[k - 1]) + " and " +
                        std::to_string(perm[k]) + " coincide (merge duplicates first)");
    }
  }
  RangeEncoder enc;
  if (s == PositionScheme::kPaper) {
    geom::EncodePaperPositions(bits, cells, enc);
    std::iota(perm.begin(), perm.end(), 0u);
  } else if (s == PositionScheme::kSet) {
    std::vector<Cell> sorted(cells.size());
    for (size_t k = 0; k < perm.size(); ++k) sorted[k] = cells[perm[k]];
    geom::EncodeSetPositions(bits, sorted, enc);
  } else {
    return Status(ErrorCode::kInvalidArgument, "EncodePositions: unknown scheme");
  }
  Bytes out = enc.Finish();
  geom::PadToMinimum(&out, cells.size());
  if (order) *order = std::move(perm);
  return out;
}

}  // namespace

Result<Bytes> EncodePositions(PositionScheme s, int bits, std::span<const Cell> cells,
                              std::vector<uint32_t>* order) {
  return GuardApi("EncodePositions", [&] { return EncodePositionsUnguarded(s, bits, cells, order); });
}

namespace {

Result<std::vector<Cell>> DecodePositionsUnguarded(PositionScheme s, int bits, uint32_t count,
                                          ByteView payload, uint64_t payload_offset) {
  CSRBF_RETURN_IF_ERROR(CheckBits(bits));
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
