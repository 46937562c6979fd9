// Fuzz target: the whole decoder, bytes to an evaluable implicit (spec §2-§12).
// Invariants on success: streaming decode in pieces equals the one-shot
// decode, every decoded value is finite, and f can be evaluated.
#include <bit>
#include <cmath>

#include "csrbf/decoder.h"
#include "csrbf/dump.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::DecodeOptions opt;
  opt.limits.max_points = 1 << 16;  // keep each run fast; the spec maximum is tested elsewhere
  auto whole = csrbf::DecodeFile(csrbf::ByteView(data, size), opt);
  if (!whole.ok()) return 0;
  csrbf::StreamDecoder s(opt);
  const size_t step = 1 + (size ? data[size / 2] % 113 : 0);
  for (size_t pos = 0; pos < size; pos += step)
    if (!s.Push(csrbf::ByteView(data + pos, std::min(step, size - pos))).ok()) csrbf::fuzz::Violated();
  if (!s.Finish().ok()) csrbf::fuzz::Violated();
  if (csrbf::CanonicalDump(s.result()) != csrbf::CanonicalDump(*whole)) csrbf::fuzz::Violated();
  for (const csrbf::Vec3& c : whole->centers)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) csrbf::fuzz::Violated();
  auto f = whole->MakeImplicit();
  if (!f.ok()) csrbf::fuzz::Violated();
  csrbf::Vec3 g;
  (void)f->ValueAndGradient(whole->positions[0], &g);
  return 0;
}
