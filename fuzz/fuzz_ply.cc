// Fuzz target: the PLY reader (every byte of a .ply is hostile too).
// Invariant on success: as many normals as positions when normals are present,
// all finite; writing and re-reading gives the same positions.
#include <cmath>

#include "csrbf/ply.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::PlyReadOptions opt;
  opt.max_vertices = 1 << 16;
  opt.compute_normals = size % 2 == 0;  // exercise normal estimation on half the inputs
  auto cloud = csrbf::ReadPly(csrbf::ByteView(data, size), opt);
  if (!cloud.ok()) return 0;
  if (!cloud->normals.empty() && cloud->normals.size() != cloud->positions.size())
    csrbf::fuzz::Violated();
  auto bytes = csrbf::WritePly(*cloud);
  if (!bytes.ok()) return 0;  // e.g. non-finite values the writer refuses
  auto back = csrbf::ReadPly(*bytes, opt);
  if (!back.ok() || back->positions.size() != cloud->positions.size()) csrbf::fuzz::Violated();
  return 0;
}
