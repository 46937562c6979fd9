// spec §6: range encoder.
#include <cassert>

#include "codec/entropy/encode/range_encoder.h"

namespace csrbf {

// spec §6.2: emit the top byte of the 32-bit window, resolving carries. A byte
// 0xFF may still receive a carry, so runs of them wait in cache_size_.
void RangeEncoder::ShiftLow() {
  ++shifts_;
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    uint8_t byte = cache_;
    do {
      if (first_byte_) {
        assert(uint8_t(byte + carry) == 0);  // the leading byte is always 0
        first_byte_ = false;
      } else {
        out_.push_back(static_cast<uint8_t>(byte + carry));
      }
      byte = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::EncodeRange(uint32_t start, uint32_t size, uint32_t total) {
  assert(size >= 1 && start + size <= total && total <= kMaxRangeTotal);
  const uint32_t r = range_ / total;
  low_ += uint64_t{r} * start;
  range_ = r * size;
  Renormalize();
}

void RangeEncoder::EncodeSymbol(FrequencyModel& model, uint32_t symbol) {
  EncodeRange(model.CumFreq(symbol), model.freq(symbol), model.total());
  model.Update(symbol);
}

void RangeEncoder::EncodeBits(uint32_t value, int nbits) {
  assert(nbits >= 0 && nbits <= 32);
  while (nbits > 0) {
    const int n = nbits > 16 ? 16 : nbits;
    nbits -= n;
    const uint32_t v = (value >> nbits) & ((1u << n) - 1);
    range_ >>= n;
    low_ += uint64_t{range_} * v;
    Renormalize();
  }
}

Bytes RangeEncoder::Finish() {
  final_state_.range = range_;
  // spec §6.6: the value in [low, low + range) with the most trailing zero
  // bytes in the 32-bit window; k = 4 (v = low) always qualifies.
  const uint64_t end = low_ + range_;  // exclusive
  for (int k = 0; k <= 4; ++k) {
    const uint64_t unit = uint64_t{1} << (32 - 8 * k);
    const uint64_t v = (low_ + unit - 1) & ~(unit - 1);
    if (v < end) {
      low_ = v;
      break;
    }
  }
  for (int i = 0; i < 5; ++i) ShiftLow();
  // Bytes moved: every shift but the five flushes' last one carries a real
  // byte, minus the dropped leading byte: (shifts - 5) + 4.
  final_state_.bytes = shifts_ - 1;
  for (int i = 0; i < static_cast<int>(kMaxImplicitZeroBytes) && !out_.empty() && out_.back() == 0;
       ++i) {
    out_.pop_back();
  }
  return std::move(out_);
}

}  // namespace csrbf
