// Fuzz target: the coefficient decoders (spec §10). Invariants on success: 2N
// finite values, and re-encoding them in a lossless mode round-trips bit for bit.
#include <bit>
#include <cmath>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::fuzz::Input in(data, size);
  csrbf::CoefficientCoding c;
  c.mode = csrbf::CoefficientMode(in.Byte() % 4);
  const uint8_t b = in.Byte();
  const bool lossy = c.mode == csrbf::CoefficientMode::kLossyUniform ||
                     c.mode == csrbf::CoefficientMode::kLossyAdaptive;
  c.bits = lossy ? 2 + b % 23 : 0;
  c.ppm_order = c.mode == csrbf::CoefficientMode::kLosslessPpm ? b % 9 : 0;
  const uint32_t n = 1 + in.U32() % 2048;
  // No geometry: the lossless mode decodes without prediction (spec §10.3).
  auto v = csrbf::DecodeCoefficients(c, n, {}, in.Rest(), 0);
  if (!v.ok()) return 0;
  if (v->size() != 2 * size_t{n}) csrbf::fuzz::Violated();
  for (float x : *v)
    if (!std::isfinite(x)) csrbf::fuzz::Violated();
  csrbf::CoefficientCoding lossless{csrbf::CoefficientMode::kLosslessPpm, 0, 2};
  std::vector<float> decoded;
  auto again = csrbf::EncodeCoefficients(lossless, *v, {}, &decoded);
  if (!again.ok()) csrbf::fuzz::Violated();
  auto back = csrbf::DecodeCoefficients(lossless, n, {}, *again, 0);
  if (!back.ok() || back->size() != v->size()) csrbf::fuzz::Violated();
  for (size_t i = 0; i < v->size(); ++i)
    if (std::bit_cast<uint32_t>((*back)[i]) != std::bit_cast<uint32_t>((*v)[i])) csrbf::fuzz::Violated();
  return 0;
}
