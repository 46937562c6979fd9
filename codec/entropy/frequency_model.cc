// spec §6.3: adaptive frequency model.
#include "codec/entropy/frequency_model.h"

#include <string>

namespace csrbf {

Result<FrequencyModel> FrequencyModel::Create(uint32_t alphabet_size, uint32_t increment,
                                              uint32_t limit) {
  if (alphabet_size < 1 || alphabet_size > kMaxAlphabet) {
    return Status(ErrorCode::kInvalidArgument,
                  "frequency model: alphabet size " + std::to_string(alphabet_size) +
                      " not in [1, " + std::to_string(kMaxAlphabet) + "]");
  }
  if (limit > (1u << 16) || alphabet_size > limit || increment < 1 || increment > limit / 2) {
    return Status(ErrorCode::kInvalidArgument,
                  "frequency model: need 1 <= increment <= limit/2, alphabet <= limit <= 2^16");
  }
  return FrequencyModel(alphabet_size, increment, limit);
}

FrequencyModel::FrequencyModel(uint32_t alphabet_size, uint32_t increment, uint32_t limit)
    : freq_(alphabet_size, 1), total_(alphabet_size), increment_(increment), limit_(limit) {}

uint32_t FrequencyModel::CumFreq(uint32_t s) const {
  uint32_t c = 0;
  for (uint32_t i = 0; i < s; ++i) c += freq_[i];
  return c;
}

uint32_t FrequencyModel::Find(uint32_t value, uint32_t* start) const {
  uint32_t c = 0;
  const uint32_t last = alphabet_size() - 1;
  uint32_t s = 0;
  for (; s < last; ++s) {
    if (value < c + freq_[s]) break;
    c += freq_[s];
  }
  *start = c;
  return s;
}

void FrequencyModel::Update(uint32_t s) {
  freq_[s] += increment_;
  total_ += increment_;
  if (total_ > limit_) {
    total_ = 0;
    for (uint32_t& f : freq_) {
      f = (f + 1) >> 1;
      total_ += f;
    }
  }
}

}  // namespace csrbf
