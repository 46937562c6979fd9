// Adaptive binary probability model (spec §6.4).
//
// Two-rate counter: two 15-bit estimates of P(bit = 0), a fast one (shift 4,
// learns in ~16 symbols) and a slow one (shift 7, ~128 symbols), averaged.
// Both start at 1/2 (16384). After a 0: a += (32768 - a) >> 4, b += (32768 - b)
// >> 7; after a 1: a -= a >> 4, b -= b >> 7. The shifts stop moving at the
// ends, so a stays in [15, 32753] and b in [127, 32641], and p0 = (a + b) >> 1
// stays in [71, 32697]: never 0 or 2^15, so both intervals are nonempty.
// Encoder and decoder call the same Update(); integers only.
#ifndef CSRBF_CODEC_ENTROPY_BINARY_MODEL_H_
#define CSRBF_CODEC_ENTROPY_BINARY_MODEL_H_

#include <cstdint>

namespace csrbf {

inline constexpr int kBinaryProbBits = 15;
inline constexpr uint32_t kBinaryProbOne = 1u << kBinaryProbBits;

class BinaryModel {
 public:
  // Probability of a 0, scaled by 2^15.
  uint32_t p0() const { return (uint32_t{fast_} + uint32_t{slow_}) >> 1; }
  void Update(int bit) {
    if (bit == 0) {
      // Both stay below 2^15 (the bounds above), so the sums fit uint16_t.
      fast_ = static_cast<uint16_t>(fast_ + ((kBinaryProbOne - fast_) >> 4));
      slow_ = static_cast<uint16_t>(slow_ + ((kBinaryProbOne - slow_) >> 7));
    } else {
      fast_ -= fast_ >> 4;
      slow_ -= slow_ >> 7;
    }
  }
  friend bool operator==(const BinaryModel&, const BinaryModel&) = default;

 private:
  uint16_t fast_ = kBinaryProbOne / 2;
  uint16_t slow_ = kBinaryProbOne / 2;
};

}  // namespace csrbf

#endif  // CSRBF_CODEC_ENTROPY_BINARY_MODEL_H_
