// Internal: the PLY header as declared, before any body byte is read.
#ifndef CSRBF_FIT_PLY_READ_PLY_HEADER_H_
#define CSRBF_FIT_PLY_READ_PLY_HEADER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/ply.h"
#include "csrbf/status.h"

namespace csrbf {

struct PlyPropertyDecl {
  std::string name;
  bool is_list = false;
  PlyScalarType type = PlyScalarType::kFloat32;        // value type (list: item type)
  PlyScalarType count_type = PlyScalarType::kUint8;    // list only
};

struct PlyElementDecl {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyPropertyDecl> properties;
  size_t line = 0;  // header line of the `element` keyword (1-based)
  // Fewest body bytes one instance can take (binary: scalar sizes plus list
  // count sizes; ascii: one byte per value plus separator).
  uint64_t MinInstanceBytes(bool ascii) const;
  // Most body bytes one binary instance can take (lists at the largest count
  // their count type holds); UINT64_MAX when that overflows.
  uint64_t MaxBinaryInstanceBytes() const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElementDecl> elements;
  std::vector<std::string> comments;
  std::vector<std::string> obj_info;
  size_t body_offset = 0;  // first byte after "end_header\n"
  size_t body_line = 0;    // 1-based line number of the first body line

  // The largest file this header allows: a binary body cannot extend past
  // it (bytes after it are padding); UINT64_MAX for ASCII (a value may be
  // written with any number of digits) or when the bound overflows.
  uint64_t MaxFileBytes() const;
};

size_t PlyScalarSize(PlyScalarType t);
// The range of an integer type (-inf, inf for the floating-point types).
void PlyIntRange(PlyScalarType t, double* lo, double* hi);

// Parses the header; errors name the header line. `max_header_bytes` bounds
// the search for end_header.
Result<PlyHeader> ParsePlyHeader(ByteView data, uint64_t max_header_bytes);

}  // namespace csrbf

#endif  // CSRBF_FIT_PLY_READ_PLY_HEADER_H_
