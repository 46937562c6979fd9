// Seed for randomized tests: CSRBF_SEED when set, else a fixed default; the
// value is printed so that a failure can be replayed.
#ifndef CSRBF_TESTS_CODEC_TEST_SEED_H_
#define CSRBF_TESTS_CODEC_TEST_SEED_H_

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace csrbf::testing {

inline uint64_t TestSeed() {
  static const uint64_t seed = [] {
    const char* s = std::getenv("CSRBF_SEED");
    const uint64_t v = s ? std::strtoull(s, nullptr, 10) : 20261214;
    std::printf("CSRBF_SEED=%llu\n", static_cast<unsigned long long>(v));
    return v;
  }();
  return seed;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_CODEC_TEST_SEED_H_
