// The OFFS stream: per-point off-surface halvings h_i in 0..3 (spec §7),
// present when offsurface_rule = kHalvings. One symbol per surface point in
// decoded point order, coded with an adaptive frequency model whose context is
// the previous symbol. Thread-safety: pure functions.
#ifndef CSRBF_OFFSURFACE_CODER_H_
#define CSRBF_OFFSURFACE_CODER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/status.h"

namespace csrbf {

inline constexpr uint8_t kMaxHalvings = 3;

// kInvalidArgument if any h > 3 or h is empty. Payload >= ceil(N/8) bytes.
Result<Bytes> EncodeHalvings(std::span<const uint8_t> h);
// `count` in 1..2^24. kCorrupt / kTruncated with absolute offsets.
Result<std::vector<uint8_t>> DecodeHalvings(uint32_t count, ByteView payload,
                                            uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_OFFSURFACE_CODER_H_
