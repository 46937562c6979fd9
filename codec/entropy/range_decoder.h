// spec §6: the range decoder (invariants in codec/entropy/range_coder.h).
#ifndef CSRBF_CODEC_ENTROPY_RANGE_DECODER_H_
#define CSRBF_CODEC_ENTROPY_RANGE_DECODER_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "codec/entropy/binary_model.h"
#include "codec/entropy/frequency_model.h"
#include "codec/entropy/range_coder.h"
#include "csrbf/bytes.h"
#include "csrbf/status.h"

namespace csrbf {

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
  // (prefix << 1) | DecodeBit(model): the next bit of a value decoded most
  // significant bit first.
  uint32_t DecodeNextBit(uint32_t prefix, BinaryModel& model) {
    return (prefix << 1) | static_cast<uint32_t>(DecodeBit(model));  // a bit: 0 or 1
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
      b = data_[static_cast<size_t>(consumed_)];  // below data_.size(), so it fits size_t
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

#endif  // CSRBF_CODEC_ENTROPY_RANGE_DECODER_H_
