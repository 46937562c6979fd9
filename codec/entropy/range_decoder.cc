// spec §6: range decoder. Mirrors range_encoder.cc operation for operation.
#include <string>

#include "codec/entropy/range_decoder.h"

namespace csrbf {

RangeDecoder::RangeDecoder(ByteView data, uint64_t base_offset, std::string_view what)
    : data_(data), base_offset_(base_offset), what_(what) {
  // spec §6.6: the first four bytes form the initial code value.
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | NextByte();
  if (code_ == 0xFFFFFFFFu) {  // no valid stream starts here: code < range
    corrupt_ = true;
    corrupt_at_ = 0;
  }
}

uint32_t RangeDecoder::DecodeFreq(uint32_t total) {
  r_ = range_ / total;
  uint32_t value = code_ / r_;
  if (value >= total) {
    if (!corrupt_) corrupt_at_ = consumed_;
    corrupt_ = true;
    value = total - 1;
  }
  return value;
}

void RangeDecoder::ConsumeRange(uint32_t start, uint32_t size) {
  code_ -= r_ * start;
  range_ = r_ * size;
  Renormalize();
}

uint32_t RangeDecoder::DecodeSymbol(FrequencyModel& model) {
  const uint32_t value = DecodeFreq(model.total());
  uint32_t start = 0;
  const uint32_t s = model.Find(value, &start);
  ConsumeRange(start, model.freq(s));
  model.Update(s);
  return s;
}

uint32_t RangeDecoder::DecodeBits(int nbits) {
  uint32_t result = 0;
  while (nbits > 0) {
    const int n = nbits > 16 ? 16 : nbits;
    nbits -= n;
    range_ >>= n;
    uint32_t v = code_ / range_;
    const uint32_t max = (1u << n) - 1;
    if (v > max) {
      if (!corrupt_) corrupt_at_ = consumed_;
      corrupt_ = true;
      v = max;
    }
    code_ -= v * range_;
    Renormalize();
    result = (result << n) | v;
  }
  return result;
}

Status RangeDecoder::status() const {
  if (overrun_) {
    return Status(ErrorCode::kTruncated,
                  what_ + ": arithmetic decoder ran more than 4 bytes past the end of its " +
                      std::to_string(data_.size()) + "-byte input",
                  base_offset_ + data_.size());
  }
  if (corrupt_) {
    const uint64_t at = corrupt_at_ < data_.size() ? corrupt_at_ : data_.size();
    return Status(ErrorCode::kCorrupt, what_ + ": arithmetic-coded value out of range",
                  base_offset_ + at);
  }
  return Status::Ok();
}

Status RangeDecoder::Finish() const {
  CSRBF_RETURN_IF_ERROR(status());
  // spec §6.6: whatever follows the coded bytes is zero padding.
  if (consumed_ >= data_.size()) return Status::Ok();
  for (size_t i = static_cast<size_t>(consumed_); i < data_.size(); ++i) {  // < size(): fits
    if (data_[i] != 0) {
      return Status(ErrorCode::kCorrupt,
                    what_ + ": nonzero byte after the end of the arithmetic-coded data",
                    base_offset_ + i);
    }
  }
  return Status::Ok();
}

}  // namespace csrbf
