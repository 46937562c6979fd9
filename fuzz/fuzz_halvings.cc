// Fuzz target: the OFFS decoder (spec §7). Invariant on success: N values in 0..3.
#include "csrbf/offsurface_coder.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::fuzz::Input in(data, size);
  const uint32_t n = 1 + in.U32() % 100000;
  auto h = csrbf::DecodeHalvings(n, in.Rest(), 0);
  if (!h.ok()) return 0;
  if (h->size() != n) csrbf::fuzz::Violated();
  for (uint8_t v : *h)
    if (v > 3) csrbf::fuzz::Violated();
  return 0;
}
