// PLY body parsing (see ply.h for the contract).
//
// One value source per encoding: BinarySource reads fixed-size scalars of
// either byte order through bounds checks; AsciiSource reads whitespace-
// separated tokens and tracks the line number. Both keep the first error and
// then return false forever, so loops stop at once (every successful read
// consumes at least one byte, so no loop can spin without consuming input).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "csrbf/normals.h"
#include "csrbf/ply.h"
#include "fit/io/ply_header.h"
#include "format/api_guard.h"

namespace csrbf {

std::string_view PlyScalarTypeName(PlyScalarType t) {
  switch (t) {
    case PlyScalarType::kInt8: return "char";
    case PlyScalarType::kUint8: return "uchar";
    case PlyScalarType::kInt16: return "short";
    case PlyScalarType::kUint16: return "ushort";
    case PlyScalarType::kInt32: return "int";
    case PlyScalarType::kUint32: return "uint";
    case PlyScalarType::kFloat32: return "float";
    case PlyScalarType::kFloat64: return "double";
  }
  return "float";
}

std::string_view NormalSourceName(NormalSource s) {
  switch (s) {
    case NormalSource::kNone: return "none";
    case NormalSource::kFromFile: return "file";
    case NormalSource::kFromFaces: return "faces";
    case NormalSource::kEstimated: return "estimated";
  }
  return "none";
}

namespace {

bool IsInteger(PlyScalarType t) {
  return t != PlyScalarType::kFloat32 && t != PlyScalarType::kFloat64;
}

// Range of an integer type, for ASCII values.
void IntRange(PlyScalarType t, double* lo, double* hi) {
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

class Source {
 public:
  virtual ~Source() = default;
  virtual bool Read(PlyScalarType t, double* v) = 0;
  virtual uint64_t remaining() const = 0;
  // "line 12" or "byte 3456" for messages; offset for Status.
  virtual std::string Where() const = 0;
  virtual uint64_t Offset() const = 0;
  const std::optional<Status>& error() const { return error_; }
  bool Fail(ErrorCode code, const std::string& msg) {
    if (!error_) error_ = Status(code, "PLY body " + Where() + ": " + msg, Offset());
    return false;
  }

 protected:
  std::optional<Status> error_;
};

class BinarySource final : public Source {
 public:
  BinarySource(ByteView data, size_t pos, bool big_endian)
      : data_(data), pos_(pos), big_(big_endian) {}
  bool Read(PlyScalarType t, double* v) override {
    if (error_) return false;
    const size_t n = PlyScalarSize(t);
    if (data_.size() - pos_ < n) return Fail(ErrorCode::kTruncated, "input ends inside a value");
    uint8_t b[8];
    for (size_t i = 0; i < n; ++i) b[i] = data_[pos_ + (big_ ? n - 1 - i : i)];
    pos_ += n;
    uint64_t u = 0;
    for (size_t i = 0; i < n; ++i) u |= uint64_t{b[i]} << (8 * i);
    switch (t) {
      case PlyScalarType::kInt8: *v = static_cast<int8_t>(u); break;
      case PlyScalarType::kUint8: *v = static_cast<uint8_t>(u); break;
      case PlyScalarType::kInt16: *v = static_cast<int16_t>(u); break;
      case PlyScalarType::kUint16: *v = static_cast<uint16_t>(u); break;
      case PlyScalarType::kInt32: *v = static_cast<int32_t>(u); break;
      case PlyScalarType::kUint32: *v = static_cast<uint32_t>(u); break;
      case PlyScalarType::kFloat32: {
        const uint32_t w = static_cast<uint32_t>(u);
        float f;
        std::memcpy(&f, &w, 4);
        *v = f;
        break;
      }
      case PlyScalarType::kFloat64: {
        double d;
        std::memcpy(&d, &u, 8);
        *v = d;
        break;
      }
    }
    return true;
  }
  uint64_t remaining() const override { return data_.size() - pos_; }
  std::string Where() const override { return "byte " + std::to_string(pos_); }
  uint64_t Offset() const override { return pos_; }
  size_t pos() const { return pos_; }

 private:
  ByteView data_;
  size_t pos_;
  bool big_;
};

class AsciiSource final : public Source {
 public:
  AsciiSource(ByteView data, size_t pos, size_t line)
      : text_(reinterpret_cast<const char*>(data.data()), data.size()),
        pos_(pos),
        line_(line),
        token_start_(pos) {}
  bool Read(PlyScalarType t, double* v) override {
    if (error_) return false;
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return Fail(ErrorCode::kTruncated, "input ends before all values");
    size_t end = pos_;
    while (end < text_.size() && !IsSpace(text_[end])) ++end;
    const char* b = text_.data() + pos_;
    const char* e = text_.data() + end;
    token_start_ = pos_;
    double d = 0;
    auto [ptr, ec] = std::from_chars(b, e, d);
    if (ec == std::errc::result_out_of_range) {
      return Fail(ErrorCode::kCorrupt, Quote(b, e) + " is out of range");
    }
    if (ec != std::errc() || ptr != e) {
      return Fail(ErrorCode::kCorrupt, Quote(b, e) + " is not a number");
    }
    if (IsInteger(t)) {
      double lo, hi;
      IntRange(t, &lo, &hi);
      if (!(d == std::floor(d) && d >= lo && d <= hi)) {
        std::string msg = Quote(b, e);
        msg += " is not a valid ";
        msg += PlyScalarTypeName(t);
        return Fail(ErrorCode::kCorrupt, msg);
      }
    } else if (t == PlyScalarType::kFloat32) {
      d = static_cast<float>(d);  // what a float32 property holds
    }
    pos_ = end;
    *v = d;
    return true;
  }
  uint64_t remaining() const override { return text_.size() - pos_; }
  std::string Where() const override { return "line " + std::to_string(line_); }
  uint64_t Offset() const override { return token_start_; }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  // The token, at most 40 characters, in quotes (built by appending: GCC 12
  // warns falsely on operator+ chains here).
  static std::string Quote(const char* b, const char* e) {
    std::string s(1, '"');
    s.append(b, std::min<size_t>(static_cast<size_t>(e - b), 40));
    s.push_back('"');
    return s;
  }
  std::string_view text_;
  size_t pos_;
  size_t line_;
  size_t token_start_;
};

struct VertexLayout {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1;
};

int Find(const PlyElementDecl& e, std::string_view name) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (!e.properties[i].is_list && e.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool IsIndexList(const PlyPropertyDecl& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") && IsInteger(p.type);
}

Result<PointCloud> ReadPlyUnguarded(ByteView data, const PlyReadOptions& options) {
  CSRBF_ASSIGN_OR_RETURN(PlyHeader header, ParsePlyHeader(data, options.max_header_bytes));
  const bool ascii = header.format == PlyFormat::kAscii;

  // Locate the vertex element and its coordinates before reading anything.
  const PlyElementDecl* vertex = nullptr;
  for (const PlyElementDecl& e : header.elements) {
    if (e.name == "vertex") vertex = &e;
  }
  if (!vertex) return Status(ErrorCode::kCorrupt, "PLY header: no vertex element");
  VertexLayout lay;
  lay.x = Find(*vertex, "x");
  lay.y = Find(*vertex, "y");
  lay.z = Find(*vertex, "z");
  lay.nx = Find(*vertex, "nx");
  lay.ny = Find(*vertex, "ny");
  lay.nz = Find(*vertex, "nz");
  if (lay.x < 0 || lay.y < 0 || lay.z < 0) {
    return Status(ErrorCode::kCorrupt, "PLY header line " + std::to_string(vertex->line) +
                                           ": vertex element lacks scalar x, y or z");
  }
  const bool file_normals = lay.nx >= 0 && lay.ny >= 0 && lay.nz >= 0;
  if (vertex->count > options.max_vertices || vertex->count > 0xffffffffu) {
    return Status(ErrorCode::kLimitExceeded, "PLY header line " + std::to_string(vertex->line) +
                                                 ": " + std::to_string(vertex->count) +
                                                 " vertices exceed the limit of " +
                                                 std::to_string(options.max_vertices));
  }

  std::unique_ptr<Source> src;
  if (ascii) {
    src = std::make_unique<AsciiSource>(data, header.body_offset, header.body_line);
  } else {
    src = std::make_unique<BinarySource>(data, header.body_offset,
                                         header.format == PlyFormat::kBinaryBigEndian);
  }

  PointCloud cloud;
  cloud.comments = header.comments;
  cloud.obj_info = header.obj_info;
  cloud.position_type = vertex->properties[lay.x].type;
  if (file_normals) cloud.normal_type = vertex->properties[lay.nx].type;
  std::vector<std::array<uint32_t, 3>> triangles;
  bool has_faces = false;
  const uint64_t nverts = vertex->count;

  std::vector<double> row;
  std::vector<int64_t> list;
  for (const PlyElementDecl& e : header.elements) {
    if (e.count == 0) continue;
    const uint64_t min_bytes = e.MinInstanceBytes(ascii);
    if (min_bytes == 0) continue;  // no properties: an instance holds no data
    // Bound the count by the bytes left before allocating (ASCII: the last
    // value needs no separator, hence the +1).
    if (e.count > (src->remaining() + 1) / min_bytes) {
      return Status(ErrorCode::kTruncated,
                    "PLY element " + e.name + " (header line " + std::to_string(e.line) +
                        "): " + std::to_string(e.count) + " instances cannot fit in the " +
                        std::to_string(src->remaining()) + " bytes left",
                    src->Offset());
    }
    const bool is_vertex = &e == vertex;
    const bool is_face = e.name == "face";
    const bool is_strip = e.name == "tristrips";
    if (is_vertex) {
      cloud.positions.resize(nverts);
      if (file_normals) cloud.normals.resize(nverts);
      if (options.keep_extra_properties) {
        for (size_t p = 0; p < e.properties.size(); ++p) {
          const int ip = static_cast<int>(p);
          if (e.properties[p].is_list || ip == lay.x || ip == lay.y || ip == lay.z ||
              (file_normals && (ip == lay.nx || ip == lay.ny || ip == lay.nz))) {
            continue;
          }
          cloud.extra.push_back({e.properties[p].name, e.properties[p].type, {}});
          cloud.extra.back().values.resize(nverts);
        }
      }
    }
    row.assign(e.properties.size(), 0.0);
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyPropertyDecl& prop = e.properties[p];
        if (!prop.is_list) {
          if (!src->Read(prop.type, &row[p])) return *src->error();
          continue;
        }
        double count_d;
        if (!src->Read(prop.count_type, &count_d)) return *src->error();
        if (count_d < 0) {
          src->Fail(ErrorCode::kCorrupt, "negative list length in " + e.name);
          return *src->error();
        }
        const uint64_t count = static_cast<uint64_t>(count_d);
        const uint64_t item = ascii ? 2 : PlyScalarSize(prop.type);
        if (count > (src->remaining() + 1) / item) {
          src->Fail(ErrorCode::kTruncated, "list of " + std::to_string(count) +
                                               " items runs past the end of the input");
          return *src->error();
        }
        const bool use = (is_face || is_strip) && IsIndexList(prop);
        list.clear();
        for (uint64_t k = 0; k < count; ++k) {
          double v;
          if (!src->Read(prop.type, &v)) return *src->error();
          if (use) list.push_back(static_cast<int64_t>(v));
        }
        if (!use) continue;
        has_faces = true;
        for (int64_t v : list) {
          if (v >= static_cast<int64_t>(nverts) || (v < 0 && !(is_strip && v == -1))) {
            src->Fail(ErrorCode::kCorrupt, e.name + " " + std::to_string(i) + " refers to vertex " +
                                               std::to_string(v) + " of " + std::to_string(nverts));
            return *src->error();
          }
        }
        if (!options.compute_normals && !options.keep_triangles) continue;
        if (is_face) {
          for (size_t k = 2; k < list.size(); ++k) {  // fan
            triangles.push_back({static_cast<uint32_t>(list[0]), static_cast<uint32_t>(list[k - 1]),
                                 static_cast<uint32_t>(list[k])});
          }
        } else {
          // Strip: restart at -1; odd triangles swap to keep the winding.
          size_t start = 0;
          for (size_t k = 0; k <= list.size(); ++k) {
            if (k < list.size() && list[k] != -1) continue;
            for (size_t t = start + 2; t < k; ++t) {
              const bool odd = (t - start) % 2 == 1;
              uint32_t a = static_cast<uint32_t>(list[t - 2]), b = static_cast<uint32_t>(list[t - 1]),
                       c = static_cast<uint32_t>(list[t]);
              if (odd) std::swap(a, b);
              if (a != b && b != c && a != c) triangles.push_back({a, b, c});
            }
            start = k + 1;
          }
        }
      }
      if (is_vertex) {
        const Vec3 p{row[lay.x], row[lay.y], row[lay.z]};
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          src->Fail(ErrorCode::kCorrupt, "vertex " + std::to_string(i) + " is not finite");
          return *src->error();
        }
        cloud.positions[i] = p;
        if (file_normals) cloud.normals[i] = {row[lay.nx], row[lay.ny], row[lay.nz]};
        size_t x = 0;
        for (size_t p2 = 0; p2 < e.properties.size() && options.keep_extra_properties; ++p2) {
          if (x < cloud.extra.size() && e.properties[p2].name == cloud.extra[x].name) {
            cloud.extra[x++].values[i] = row[p2];
          }
        }
      }
    }
  }
  // Trailing bytes after the last element are tolerated (some writers pad).

  if (file_normals) {
    cloud.normal_source = NormalSource::kFromFile;
    // Normalize what the file gives; a zero or non-finite normal is corrupt
    // input for an oriented point set.
    for (size_t i = 0; i < cloud.normals.size(); ++i) {
      Vec3& n = cloud.normals[i];
      const double len = Norm(n);
      if (!(len > 0) || !std::isfinite(len)) {
        return Status(ErrorCode::kCorrupt, "PLY vertex " + std::to_string(i) +
                                               ": normal is zero or not finite");
      }
      if (std::fabs(len - 1.0) > 1e-12) n = (1.0 / len) * n;
    }
  } else if (options.compute_normals && !cloud.positions.empty()) {
    if (has_faces && !triangles.empty()) {
      std::vector<uint8_t> missing;
      CSRBF_ASSIGN_OR_RETURN(cloud.normals, FaceNormals(cloud.positions, triangles, &missing));
      // Outward for closed shapes: trust the winding only up to its global
      // sign (the Stanford bunny, for one, is wound inward).
      if (SignedVolume(cloud.positions, triangles) < 0) {
        cloud.normals_flipped = true;
        for (Vec3& n : cloud.normals) n = -1.0 * n;
      }
      cloud.normals_patched =
          PatchMissingNormals(cloud.positions, missing, cloud.normals, options.estimate_neighbors);
      cloud.normal_source = NormalSource::kFromFaces;
    } else if (cloud.positions.size() >= 3) {
      CSRBF_ASSIGN_OR_RETURN(cloud.normals,
                             EstimateNormals(cloud.positions, options.estimate_neighbors));
      cloud.normal_source = NormalSource::kEstimated;
    }
  }
  if (options.keep_triangles) cloud.triangles = std::move(triangles);
  return cloud;
}

}  // namespace

Result<PointCloud> ReadPly(ByteView data, const PlyReadOptions& options) {
  return GuardApi("ReadPly", [&] { return ReadPlyUnguarded(data, options); });
}

namespace {

Result<PointCloud> ReadPlyFileUnguarded(const std::string& path, const PlyReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(ErrorCode::kIoError, "cannot open " + path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Status(ErrorCode::kIoError, "cannot size " + path);
  in.seekg(0, std::ios::beg);
  Bytes bytes(static_cast<size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    return Status(ErrorCode::kIoError, "cannot read " + path);
  }
  auto r = ReadPly(bytes, options);
  if (!r.ok()) return r.status().WithContext(path);
  return r;
}

}  // namespace

Result<PointCloud> ReadPlyFile(const std::string& path, const PlyReadOptions& options) {
  return GuardApi("ReadPlyFile", [&] { return ReadPlyFileUnguarded(path, options); });
}

}  // namespace csrbf
