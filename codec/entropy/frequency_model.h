// Adaptive multi-symbol frequency model (spec §6.3).
//
// Alphabet size A in [1, kMaxAlphabet]. Every symbol starts with frequency 1.
// After coding symbol s: freq[s] += increment, total += increment; then, if
// total > limit, every frequency becomes (freq + 1) >> 1 (so it stays >= 1)
// and total is recomputed. Constraints, checked by Create(): 1 <= increment,
// A <= limit, increment <= limit / 2, limit <= 2^16 (= kMaxRangeTotal), so
// total <= 2^16 whenever a symbol is coded and r = range / total >= 2^8.
// Defaults: increment 32, limit 2^16 (fast learning, 16-bit precision).
// Encoder and decoder call the same Update(); integers only. Symbols are
// looked up by a linear scan (alphabets in this format are small); the coded
// bits do not depend on how the decoder searches.
#ifndef CSRBF_CODEC_ENTROPY_FREQUENCY_MODEL_H_
#define CSRBF_CODEC_ENTROPY_FREQUENCY_MODEL_H_

#include <cstdint>
#include <vector>

#include "csrbf/status.h"

namespace csrbf {

class FrequencyModel {
 public:
  static constexpr uint32_t kMaxAlphabet = 1u << 12;
  static constexpr uint32_t kDefaultIncrement = 32;
  static constexpr uint32_t kDefaultLimit = 1u << 16;

  // Validates the parameters (kInvalidArgument otherwise).
  static Result<FrequencyModel> Create(uint32_t alphabet_size,
                                       uint32_t increment = kDefaultIncrement,
                                       uint32_t limit = kDefaultLimit);
  // Same, for parameters that are compile-time constants known to be valid.
  explicit FrequencyModel(uint32_t alphabet_size, uint32_t increment = kDefaultIncrement,
                          uint32_t limit = kDefaultLimit);

  uint32_t alphabet_size() const { return static_cast<uint32_t>(freq_.size()); }
  uint32_t total() const { return total_; }
  uint32_t freq(uint32_t s) const { return freq_[s]; }
  // Sum of freq over symbols < s.
  uint32_t CumFreq(uint32_t s) const;
  // The symbol s with CumFreq(s) <= value < CumFreq(s) + freq(s); value < total.
  // Writes CumFreq(s) to *start.
  uint32_t Find(uint32_t value, uint32_t* start) const;
  void Update(uint32_t s);

  friend bool operator==(const FrequencyModel&, const FrequencyModel&) = default;

 private:
  std::vector<uint32_t> freq_;
  uint32_t total_ = 0;
  uint32_t increment_ = 0;
  uint32_t limit_ = 0;
};

}  // namespace csrbf

#endif  // CSRBF_CODEC_ENTROPY_FREQUENCY_MODEL_H_
