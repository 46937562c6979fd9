// spec §8: POSN stream encoding entry point, argument validation, dispatch.
#include <algorithm>
#include <numeric>
#include <string>

#include "codec/geom/encode/position_schemes_encode.h"
#include "codec/geom/position_schemes.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Result<Bytes> EncodePositionsUnguarded(PositionScheme s, int bits, std::span<const Cell> cells,
                              std::vector<uint32_t>* order) {
  CSRBF_RETURN_IF_ERROR(geom::CheckPositionBits(bits));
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

}  // namespace csrbf
