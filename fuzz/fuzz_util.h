// Helpers shared by the fuzz targets: carve parameters off the front of the
// input so one byte string drives both the parameters and the payload.
#ifndef CSRBF_FUZZ_FUZZ_UTIL_H_
#define CSRBF_FUZZ_FUZZ_UTIL_H_

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "csrbf/bytes.h"

namespace csrbf::fuzz {

class Input {
 public:
  Input(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t Byte() { return size_ ? (--size_, *data_++) : 0; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(Byte()) << (8 * i);
    return v;
  }
  ByteView Rest() const { return ByteView(data_, size_); }

 private:
  const uint8_t* data_;
  size_t size_;
};

// An invariant failed: crash so the fuzzer records the input.
[[noreturn]] inline void Violated() { std::abort(); }

}  // namespace csrbf::fuzz

#endif  // CSRBF_FUZZ_FUZZ_UTIL_H_
