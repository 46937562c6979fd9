// spec §6: the range encoder (invariants in codec/entropy/range_coder.h).
// Encoder side only: not in the decoder-only library.
#ifndef CSRBF_CODEC_ENTROPY_ENCODE_RANGE_ENCODER_H_
#define CSRBF_CODEC_ENTROPY_ENCODE_RANGE_ENCODER_H_

#include <cstdint>

#include "codec/entropy/binary_model.h"
#include "codec/entropy/frequency_model.h"
#include "codec/entropy/range_coder.h"
#include "csrbf/bytes.h"

namespace csrbf {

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

}  // namespace csrbf

#endif  // CSRBF_CODEC_ENTROPY_ENCODE_RANGE_ENCODER_H_
