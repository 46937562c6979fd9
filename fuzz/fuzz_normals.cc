// Fuzz target: the normal decoders (spec §9), with positions carved from the
// input. Invariant on success: every decoded normal is a finite unit vector.
#include <cmath>
#include <vector>

#include "csrbf/normal_coder.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::fuzz::Input in(data, size);
  const auto scheme = csrbf::NormalScheme(in.Byte() % 3);
  const int bits = 2 + in.Byte() % 15;
  const uint32_t count = 1 + in.Byte() % 200;
  std::vector<csrbf::Vec3> positions(count);
  for (uint32_t i = 0; i < count; ++i)
    positions[i] = {double(in.Byte()), double(in.Byte()), double(in.Byte())};
  auto normals = csrbf::DecodeNormals(scheme, bits, positions, in.Rest(), 0);
  if (!normals.ok()) return 0;
  if (normals->size() != count) csrbf::fuzz::Violated();
  for (const csrbf::Vec3& n : *normals)
    if (!(std::abs(csrbf::Norm(n) - 1) < 1e-9)) csrbf::fuzz::Violated();
  return 0;
}
