// Adaptive binary range coder shared by every stream of the format (spec §6).
// This header holds what both directions share; the decoder is
// codec/entropy/range_decoder.h, the encoder (encoder side only, not in
// libcsrbfcodec_dec) codec/entropy/encode/range_encoder.h.
//
// READ ME FIRST: invariants both sides keep, bit for bit.
// - State: `range` is 32 bits and after every renormalisation lies in
//   [2^24, 2^32). The encoder's `low` is 33 bits (bit 32 is a pending carry);
//   the decoder's `code` is 32 bits with code < range for every valid stream.
// - Renormalisation (spec §6.2): while range < 2^24, shift one byte: the
//   encoder emits the top byte of low through a one-byte cache plus a count of
//   pending 0xFF bytes (exact carry propagation, LZMA style); the decoder shifts
//   in the next payload byte.
// - Coding an interval [start, start+size) out of `total` (spec §6.3):
//   r = floor(range / total); low += r*start; range = r*size. total <= 2^16, so
//   r >= 2^8 and range never reaches 0. Binary models (spec §6.4) use
//   bound = (range >> 15) * p0 with p0 in [71, 32697]. Raw ("bypass") bits use
//   range >>= n, n <= 16 per step (spec §6.5).
// - Output (spec §6.6): the always-zero first byte of the LZMA scheme is not
//   written; at Finish the encoder picks the value in [low, low+range) with the
//   most trailing zero bytes, flushes it, and drops up to 4 trailing zero bytes.
//   The decoder reads 0 for bytes past the end of its input; needing more than
//   4 such bytes is kTruncated. Bytes after the coded data must be zero.
// - Integer arithmetic only; no floating point anywhere on this path.
// - Final state (spec §6.7): range plus the number of bytes the coder moved
//   (encoder: bytes it would have written before dropping trailing zeros;
//   decoder: bytes it consumed, counting implicit zeros). Equal on both sides
//   for every valid stream; tests compare them.
//
// The decoder never throws and never loops without consuming input: every
// renormalisation step consumes a byte (real or implicit zero), and errors are
// sticky flags checked by the caller (`ok()`, `Finish()`), so hot loops stay
// branch-light. Callers bound their own loops by counts checked up front.
#ifndef CSRBF_CODEC_ENTROPY_RANGE_CODER_H_
#define CSRBF_CODEC_ENTROPY_RANGE_CODER_H_

#include <cstdint>

namespace csrbf {

// spec §6.2: renormalisation threshold.
inline constexpr uint32_t kRangeTop = 1u << 24;
// spec §6.3: the largest `total` EncodeRange/DecodeFreq accept.
inline constexpr uint32_t kMaxRangeTotal = 1u << 16;
// spec §6.6: implicit zero bytes the decoder may read past its input.
inline constexpr uint32_t kMaxImplicitZeroBytes = 4;

// What both sides report after the last symbol (spec §6.7).
struct RangeCoderFinalState {
  uint32_t range = 0;
  uint64_t bytes = 0;
  friend bool operator==(const RangeCoderFinalState&, const RangeCoderFinalState&) = default;
};

// Model headers name both directions; only encoder-side code completes the
// encoder's type.
class RangeEncoder;
class RangeDecoder;

}  // namespace csrbf

#endif  // CSRBF_CODEC_ENTROPY_RANGE_CODER_H_
