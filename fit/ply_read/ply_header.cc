// PLY header parsing. The header is ASCII lines ending in "\n" (a "\r" before
// it is tolerated); keywords: ply, format, comment, obj_info, element,
// property, end_header.
#include "fit/ply_read/ply_header.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

namespace csrbf {
namespace {

bool ParseType(std::string_view s, PlyScalarType* t) {
  struct Entry {
    std::string_view name;
    PlyScalarType type;
  };
  static constexpr Entry kTypes[] = {
      {"char", PlyScalarType::kInt8},      {"int8", PlyScalarType::kInt8},
      {"uchar", PlyScalarType::kUint8},    {"uint8", PlyScalarType::kUint8},
      {"short", PlyScalarType::kInt16},    {"int16", PlyScalarType::kInt16},
      {"ushort", PlyScalarType::kUint16},  {"uint16", PlyScalarType::kUint16},
      {"int", PlyScalarType::kInt32},      {"int32", PlyScalarType::kInt32},
      {"uint", PlyScalarType::kUint32},    {"uint32", PlyScalarType::kUint32},
      {"float", PlyScalarType::kFloat32},  {"float32", PlyScalarType::kFloat32},
      {"double", PlyScalarType::kFloat64}, {"float64", PlyScalarType::kFloat64},
  };
  for (const Entry& e : kTypes) {
    if (e.name == s) {
      *t = e.type;
      return true;
    }
  }
  return false;
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Saturating arithmetic for the size bounds of MaxFileBytes.
uint64_t AddSat(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }
uint64_t MulSat(uint64_t a, uint64_t b) { return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b; }

bool AllBlank(std::string_view s) {
  for (char c : s)
    if (!IsSpace(c)) return false;
  return true;
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !IsSpace(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::string_view RestAfterKeyword(std::string_view line, std::string_view keyword) {
  std::string_view rest = line.substr(keyword.size());
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
  while (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
  return rest;
}

}  // namespace

size_t PlyScalarSize(PlyScalarType t) {
  switch (t) {
    case PlyScalarType::kInt8:
    case PlyScalarType::kUint8: return 1;
    case PlyScalarType::kInt16:
    case PlyScalarType::kUint16: return 2;
    case PlyScalarType::kInt32:
    case PlyScalarType::kUint32:
    case PlyScalarType::kFloat32: return 4;
    case PlyScalarType::kFloat64: return 8;
  }
  return 1;
}

void PlyIntRange(PlyScalarType t, double* lo, double* hi) {
  switch (t) {
    case PlyScalarType::kInt8: *lo = -128; *hi = 127; return;
    case PlyScalarType::kUint8: *lo = 0; *hi = 255; return;
    case PlyScalarType::kInt16: *lo = -32768; *hi = 32767; return;
    case PlyScalarType::kUint16: *lo = 0; *hi = 65535; return;
    case PlyScalarType::kInt32: *lo = -2147483648.0; *hi = 2147483647.0; return;
    case PlyScalarType::kUint32: *lo = 0; *hi = 4294967295.0; return;
    default: *lo = -INFINITY; *hi = INFINITY; return;
  }
}

uint64_t PlyElementDecl::MinInstanceBytes(bool ascii) const {
  uint64_t n = 0;
  for (const PlyPropertyDecl& p : properties) {
    // A list costs at least its count (an empty list).
    n += ascii ? 2 : PlyScalarSize(p.is_list ? p.count_type : p.type);
  }
  return n;
}

uint64_t PlyElementDecl::MaxBinaryInstanceBytes() const {
  uint64_t n = 0;
  for (const PlyPropertyDecl& p : properties) {
    double lo = 0, most_items = 0;  // count types are integer types (ParsePlyHeader)
    if (p.is_list) PlyIntRange(p.count_type, &lo, &most_items);
    n = AddSat(n, p.is_list ? AddSat(PlyScalarSize(p.count_type),
                                     MulSat(static_cast<uint64_t>(most_items), PlyScalarSize(p.type)))
                            : PlyScalarSize(p.type));
  }
  return n;
}

uint64_t PlyHeader::MaxFileBytes() const {
  if (format == PlyFormat::kAscii) return UINT64_MAX;
  uint64_t n = body_offset;
  for (const PlyElementDecl& e : elements) n = AddSat(n, MulSat(e.count, e.MaxBinaryInstanceBytes()));
  return n;
}

Result<PlyHeader> ParsePlyHeader(ByteView data, uint64_t max_header_bytes) {
  PlyHeader h;
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  size_t pos = 0;
  size_t line_no = 0;
  bool saw_format = false, saw_end = false;
  auto error = [&](ErrorCode code, const std::string& what) {
    return Status(code, "PLY header line " + std::to_string(line_no) + ": " + what);
  };
  while (!saw_end) {
    if (pos >= text.size()) {
      ++line_no;
      return error(ErrorCode::kTruncated, "input ends before end_header");
    }
    if (pos > max_header_bytes) {
      return error(ErrorCode::kLimitExceeded,
                   "no end_header within " + std::to_string(max_header_bytes) + " bytes");
    }
    const size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) {
      ++line_no;
      // Say "not a PLY" from the first bytes, before a whole line arrives
      // (a stream of zeros has no newline at all).
      const std::string_view start = text.substr(pos);
      const size_t n = std::min<size_t>(start.size(), 3);
      if (line_no == 1 && (start.substr(0, n) != std::string_view("ply").substr(0, n) ||
                           !AllBlank(start.substr(n)))) {
        return Status(ErrorCode::kBadMagic, "not a PLY file: first line is not \"ply\"", 0);
      }
      if (text.size() > max_header_bytes) {
        return error(ErrorCode::kLimitExceeded,
                     "no end_header within " + std::to_string(max_header_bytes) + " bytes");
      }
      return error(ErrorCode::kTruncated, "header line not terminated by a newline");
    }
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::vector<std::string_view> w = Split(line);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") {
        return Status(ErrorCode::kBadMagic, "not a PLY file: first line is not \"ply\"", 0);
      }
      continue;
    }
    if (w.empty()) continue;  // tolerated: blank header line
    const std::string_view kw = w[0];
    if (kw == "comment") {
      h.comments.emplace_back(RestAfterKeyword(line.substr(line.find("comment")), "comment"));
    } else if (kw == "obj_info") {
      h.obj_info.emplace_back(RestAfterKeyword(line.substr(line.find("obj_info")), "obj_info"));
    } else if (kw == "format") {
      if (saw_format) return error(ErrorCode::kCorrupt, "second format line");
      if (w.size() != 3) return error(ErrorCode::kCorrupt, "format needs a type and a version");
      if (w[1] == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (w[1] == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittleEndian;
      } else if (w[1] == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBigEndian;
      } else {
        return error(ErrorCode::kUnsupportedFeature, "unknown format \"" + std::string(w[1]) + "\"");
      }
      if (w[2] != "1.0" && w[2] != "1") {
        return error(ErrorCode::kUnsupportedVersion,
                     "PLY version \"" + std::string(w[2]) + "\" (only 1.0)");
      }
      saw_format = true;
    } else if (kw == "element") {
      if (w.size() != 3) return error(ErrorCode::kCorrupt, "element needs a name and a count");
      PlyElementDecl e;
      e.name = std::string(w[1]);
      e.line = line_no;
      const char* b = w[2].data();
      const char* end = b + w[2].size();
      auto [ptr, ec] = std::from_chars(b, end, e.count);
      if (ec != std::errc() || ptr != end) {
        return error(ErrorCode::kCorrupt, "element count \"" + std::string(w[2]) +
                                              "\" is not a non-negative integer");
      }
      for (const PlyElementDecl& other : h.elements) {
        if (other.name == e.name) return error(ErrorCode::kCorrupt, "element " + e.name + " declared twice");
      }
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) return error(ErrorCode::kCorrupt, "property before any element");
      PlyPropertyDecl p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) return error(ErrorCode::kCorrupt, "property list needs two types and a name");
        p.is_list = true;
        if (!ParseType(w[2], &p.count_type) || !ParseType(w[3], &p.type)) {
          return error(ErrorCode::kCorrupt, "unknown property type in list");
        }
        if (p.count_type == PlyScalarType::kFloat32 || p.count_type == PlyScalarType::kFloat64) {
          return error(ErrorCode::kCorrupt, "list count type must be an integer type");
        }
        p.name = std::string(w[4]);
      } else {
        if (w.size() != 3) return error(ErrorCode::kCorrupt, "property needs a type and a name");
        if (!ParseType(w[1], &p.type)) {
          return error(ErrorCode::kCorrupt, "unknown property type \"" + std::string(w[1]) + "\"");
        }
        p.name = std::string(w[2]);
      }
      for (const PlyPropertyDecl& other : h.elements.back().properties) {
        if (other.name == p.name) return error(ErrorCode::kCorrupt, "property " + p.name + " declared twice");
      }
      h.elements.back().properties.push_back(std::move(p));
    } else if (kw == "end_header") {
      saw_end = true;
    } else {
      return error(ErrorCode::kCorrupt, "unknown header keyword \"" + std::string(kw) + "\"");
    }
  }
  if (!saw_format) return error(ErrorCode::kCorrupt, "end_header before any format line");
  h.body_offset = pos;
  h.body_line = line_no + 1;
  return h;
}

}  // namespace csrbf
