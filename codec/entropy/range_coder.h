// Adaptive binary range coder shared by every stream of the format (spec §6).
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
#include <string>
#include <string_view>

#include "codec/entropy/binary_model.h"
#include "codec/entropy/frequency_model.h"
#include "csrbf/bytes.h"
#include "csrbf/status.h"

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

class RangeEncoder {
 public:
  RangeEncoder() = default;

  // Codes [start, start+size) of [0, total). Preconditions (caller bugs, not
  // checked in release): 1 <= size, start + size <= total <= kMaxRangeTotal.
  void EncodeRange(uint32_t start, uint32_t size, uint32_t total);
  // Codes `bit` (0 or 1) with `model` and updates the model (spec §6.4).
  void EncodeBit(BinaryModel& model, int bit) {
    EncodeBitP0(model.p0(), bit);
    model.Update(bit);
  }
  // The §6.4 binary decision with P(0) = p0 / 2^15, p0 in [1, 2^15 - 1], no
  // model update (the counting models of §8.3.4 supply their own p0).
  void EncodeBitP0(uint32_t p0, int bit) {
    const uint32_t bound = (range_ >> kBinaryProbBits) * p0;
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    Renormalize();
  }
  // Codes `symbol` < model.alphabet_size() and updates the model (spec §6.3).
  void EncodeSymbol(FrequencyModel& model, uint32_t symbol);
  // Codes the low `nbits` bits of `value` uniformly, most significant first,
  // in steps of at most 16 bits (spec §6.5). 0 <= nbits <= 32.
  void EncodeBits(uint32_t value, int nbits);

  // Terminates the stream (spec §6.6) and returns the bytes. The encoder must
  // not be used afterwards.
  Bytes Finish();

  // Valid after Finish().
  RangeCoderFinalState final_state() const { return final_state_; }

 private:
  void ShiftLow();
  void Renormalize() {
    while (range_ < kRangeTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }

  uint64_t low_ = 0;          // 33 significant bits
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;   // cache byte plus pending 0xFF bytes
  bool first_byte_ = true;    // the always-zero leading byte is not written
  uint64_t shifts_ = 0;
  Bytes out_;
  RangeCoderFinalState final_state_;
};

class RangeDecoder {
 public:
  // `data` is the whole coded payload (it may carry zero padding after the
  // coded bytes); `base_offset` its absolute offset in the file and `what` its
  // name, both for error messages. The view must outlive the decoder.
  RangeDecoder(ByteView data, uint64_t base_offset, std::string_view what);

  // Returns a value in [0, total) and must be followed by ConsumeRange with the
  // interval that contains it. A value that is not below `total` (possible only
  // in a corrupt stream) sets the corrupt flag and is returned as total - 1.
  uint32_t DecodeFreq(uint32_t total);
  void ConsumeRange(uint32_t start, uint32_t size);
  int DecodeBit(BinaryModel& model) {
    const int bit = DecodeBitP0(model.p0());
    model.Update(bit);
    return bit;
  }
  // Inverse of RangeEncoder::EncodeBitP0 (inline: the hot path of every
  // geometry stream).
  int DecodeBitP0(uint32_t p0) {
    const uint32_t bound = (range_ >> kBinaryProbBits) * p0;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    Renormalize();
    return bit;
  }
  uint32_t DecodeSymbol(FrequencyModel& model);
  uint32_t DecodeBits(int nbits);

  // False once the decoder has read more than kMaxImplicitZeroBytes past its
  // input or found an impossible value; decoded values are then meaningless
  // (but always in range, so callers may keep going until a check point).
  bool ok() const { return !overrun_ && !corrupt_; }
  // OK, or kTruncated / kCorrupt with the absolute byte offset.
  Status status() const;
  // status(), plus kCorrupt if any byte after the coded data is nonzero
  // (spec §6.6). Call once after the last symbol.
  Status Finish() const;

  RangeCoderFinalState final_state() const { return {range_, consumed_}; }
  uint64_t bytes_consumed() const { return consumed_; }

 private:
  uint8_t NextByte() {
    uint8_t b = 0;
    if (consumed_ < data_.size()) {
      b = data_[consumed_];
    } else if (consumed_ - data_.size() >= kMaxImplicitZeroBytes) {
      overrun_ = true;
    }
    ++consumed_;
    return b;
  }
  void Renormalize() {
    while (range_ < kRangeTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | NextByte();
    }
  }

  ByteView data_;
  uint64_t base_offset_;
  std::string what_;
  uint64_t consumed_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  uint32_t r_ = 0;  // r of the pending DecodeFreq
  bool overrun_ = false;
  bool corrupt_ = false;
  uint64_t corrupt_at_ = 0;
};

}  // namespace csrbf

#endif  // CSRBF_CODEC_ENTROPY_RANGE_CODER_H_
