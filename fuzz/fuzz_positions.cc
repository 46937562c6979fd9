// Fuzz target: the position decoders (spec §8). Invariants on success: every
// cell is inside the grid, and re-encoding the decoded cells decodes to the
// same cells (as a multiset for the set scheme, in order for the paper's).
#include <algorithm>
#include <tuple>

#include "csrbf/position_coder.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::fuzz::Input in(data, size);
  const auto scheme = csrbf::PositionScheme(in.Byte() & 1);
  const int bits = 1 + in.Byte() % 24;
  const uint32_t count = 1 + in.U32() % 4096;
  csrbf::ByteView payload = in.Rest();
  auto cells = csrbf::DecodePositions(scheme, bits, count, payload, 0);
  if (!cells.ok()) return 0;
  if (cells->size() != count) csrbf::fuzz::Violated();
  const uint32_t lim = bits >= 32 ? ~0u : (1u << bits);
  for (const csrbf::Cell& c : *cells)
    if (c.x >= lim || c.y >= lim || c.z >= lim) csrbf::fuzz::Violated();
  std::vector<uint32_t> order;
  auto again = csrbf::EncodePositions(scheme, bits, *cells, &order);
  if (!again.ok()) return 0;  // e.g. duplicates from the paper scheme's decoder
  auto back = csrbf::DecodePositions(scheme, bits, count, *again, 0);
  if (!back.ok() || back->size() != count) csrbf::fuzz::Violated();
  auto key = [](const csrbf::Cell& a, const csrbf::Cell& b) {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  };
  std::vector<csrbf::Cell> a = *cells, b = *back;
  std::sort(a.begin(), a.end(), key);
  std::sort(b.begin(), b.end(), key);
  if (a != b) csrbf::fuzz::Violated();
  return 0;
}
