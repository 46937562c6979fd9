// PLY body parsing (see ply.h for the contract).
//
// One value source per encoding: BinarySource reads fixed-size scalars of
// either byte order through bounds checks; AsciiSource reads whitespace-
// separated tokens line by line: each element instance is one line (blank
// lines between instances are tolerated), so a value missing from a line, a
// value too many, or text after the last element is an error naming the
// line, never a silently shifted vertex. Both keep the first error and then
// return false forever, so loops stop at once (every successful read consumes
// at least one byte, so no loop can spin without consuming input).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "csrbf/normals.h"
#include "csrbf/ply.h"
#include "fit/ply_read/ply_header.h"
#include "fit/ply_read/ply_read.h"
#include "format/api_guard.h"

namespace csrbf {

namespace {

bool IsInteger(PlyScalarType t) {
  return t != PlyScalarType::kFloat32 && t != PlyScalarType::kFloat64;
}

class Source {
 public:
  virtual ~Source() = default;
  // Brackets the values of instance `index` of `element` (which outlives
  // the instance); EndInstance fails when the instance's line holds more.
  virtual bool BeginInstance(const std::string& element, uint64_t index) = 0;
  virtual bool EndInstance() = 0;
  // After the last element: fails when anything but padding follows.
  virtual bool Finish() = 0;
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
  // Binary instances have no delimiters, and trailing bytes are tolerated
  // (some writers pad).
  bool BeginInstance(const std::string&, uint64_t) override { return !error_; }
  bool EndInstance() override { return !error_; }
  bool Finish() override { return !error_; }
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
  bool BeginInstance(const std::string& element, uint64_t index) override {
    if (error_) return false;
    SkipBlankLines();
    element_ = &element;
    index_ = index;
    values_ = 0;
    return true;
  }
  bool EndInstance() override {
    if (error_) return false;
    SkipBlanks();
    if (pos_ < text_.size() && text_[pos_] != '\n') {
      token_start_ = pos_;
      return Fail(ErrorCode::kCorrupt, Quote(text_.data() + pos_, text_.data() + TokenEnd()) +
                                           " after the " + std::to_string(values_) + " values of " +
                                           What() + " (one element per line)");
    }
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    return true;
  }
  bool Finish() override {
    if (error_) return false;
    SkipBlankLines();
    if (pos_ >= text_.size()) return true;
    token_start_ = pos_;
    return Fail(ErrorCode::kCorrupt, Quote(text_.data() + pos_, text_.data() + TokenEnd()) +
                                         " after the last element the header declares");
  }
  bool Read(PlyScalarType t, double* v) override {
    if (error_) return false;
    SkipBlanks();
    if (pos_ >= text_.size()) return Fail(ErrorCode::kTruncated, "input ends before all values");
    if (text_[pos_] == '\n') {
      token_start_ = pos_;
      return Fail(ErrorCode::kCorrupt, "the line ends after " + std::to_string(values_) +
                                           " values of " + What() + " (one element per line)");
    }
    size_t end = TokenEnd();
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
      PlyIntRange(t, &lo, &hi);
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
    ++values_;
    *v = d;
    return true;
  }
  uint64_t remaining() const override { return text_.size() - pos_; }
  std::string Where() const override { return "line " + std::to_string(line_); }
  uint64_t Offset() const override { return token_start_; }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  // Blanks within a line ('\r' included, for CRLF files).
  void SkipBlanks() {
    while (pos_ < text_.size() && IsSpace(text_[pos_]) && text_[pos_] != '\n') ++pos_;
  }
  void SkipBlankLines() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string What() const {
    return (element_ ? *element_ : std::string("element")) + " " + std::to_string(index_);
  }
  size_t TokenEnd() const {
    size_t end = pos_;
    while (end < text_.size() && !IsSpace(text_[end])) ++end;
    return end;
  }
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
  // The instance being read, for messages, and how many of its values were read.
  const std::string* element_ = nullptr;
  uint64_t index_ = 0;
  size_t values_ = 0;
};

// The property index of each coordinate, kNoProperty when the element has none.
constexpr size_t kNoProperty = std::numeric_limits<size_t>::max();
struct VertexLayout {
  size_t x = kNoProperty, y = kNoProperty, z = kNoProperty;
  size_t nx = kNoProperty, ny = kNoProperty, nz = kNoProperty;
};

size_t Find(const PlyElementDecl& e, std::string_view name) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (!e.properties[i].is_list && e.properties[i].name == name) return i;
  }
  return kNoProperty;
}

bool IsIndexList(const PlyPropertyDecl& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") && IsInteger(p.type);
}

Result<PointCloud> ReadUnguarded(ByteView data, const PlyReadOptions& options,
                                 const ply_internal::NormalEstimation* estimation) {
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
  if (lay.x == kNoProperty || lay.y == kNoProperty || lay.z == kNoProperty) {
    return Status(ErrorCode::kCorrupt, "PLY header line " + std::to_string(vertex->line) +
                                           ": vertex element lacks scalar x, y or z");
  }
  const bool file_normals = lay.nx != kNoProperty && lay.ny != kNoProperty && lay.nz != kNoProperty;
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
    // At most the bytes left (checked just above), so it fits size_t.
    const auto instances = static_cast<size_t>(e.count);
    const bool is_vertex = &e == vertex;
    const bool is_face = e.name == "face";
    const bool is_strip = e.name == "tristrips";
    if (is_vertex) {
      cloud.positions.resize(instances);
      if (file_normals) cloud.normals.resize(instances);
      if (options.keep_extra_properties) {
        for (size_t p = 0; p < e.properties.size(); ++p) {
          if (e.properties[p].is_list || p == lay.x || p == lay.y || p == lay.z ||
              (file_normals && (p == lay.nx || p == lay.ny || p == lay.nz))) {
            continue;
          }
          cloud.extra.push_back({e.properties[p].name, e.properties[p].type, {}});
          cloud.extra.back().values.resize(instances);
        }
      }
    }
    row.assign(e.properties.size(), 0.0);
    for (size_t i = 0; i < instances; ++i) {
      if (!src->BeginInstance(e.name, i)) return *src->error();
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
      if (!src->EndInstance()) return *src->error();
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
  if (!src->Finish()) return *src->error();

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
      cloud.normal_source = NormalSource::kFromFaces;
      if (estimation) {
        cloud.normals_patched =
            estimation->patch(cloud.positions, missing, cloud.normals, options.estimate_neighbors);
      } else if (std::find(missing.begin(), missing.end(), 1) != missing.end()) {
        // Without estimation a vertex no face touches has no normal, so
        // the cloud has none (normals are all or nothing).
        cloud.normals.clear();
        cloud.normals_flipped = false;
        cloud.normal_source = NormalSource::kNone;
      }
    } else if (estimation && cloud.positions.size() >= 3) {
      CSRBF_ASSIGN_OR_RETURN(cloud.normals,
                             estimation->estimate(cloud.positions, options.estimate_neighbors));
      cloud.normal_source = NormalSource::kEstimated;
    }
  }
  if (options.keep_triangles) cloud.triangles = std::move(triangles);
  return cloud;
}

// Where a streamed PLY body must end, known from its header: a binary body
// at PlyHeader::MaxFileBytes(); an ASCII body once a line begins past the
// last element instance (one instance per line), so an endless stream of
// lines stops there and ReadPly names that line.
class BodyEnd {
 public:
  explicit BodyEnd(const PlyHeader& h) : ascii_(h.format == PlyFormat::kAscii), scanned_(h.body_offset) {
    max_bytes_ = h.MaxFileBytes();
    for (const PlyElementDecl& e : h.elements)
      instances_ = e.count > UINT64_MAX - instances_ ? UINT64_MAX : instances_ + e.count;
  }
  // The largest size the input may have in bytes.
  uint64_t max_bytes() const { return max_bytes_; }
  // Scans what arrived since the last call; true once the body is over.
  bool Over(ByteView data) {
    if (!ascii_) return data.size() >= max_bytes_;
    for (; scanned_ < data.size(); ++scanned_) {
      const uint8_t c = data[scanned_];
      if (c == '\n') {
        in_line_ = false;
      } else if (!in_line_ && c != ' ' && c != '\t' && c != '\r') {
        in_line_ = true;
        if (++lines_ > instances_) return true;
      }
    }
    return false;
  }

 private:
  bool ascii_;
  uint64_t max_bytes_ = UINT64_MAX;
  uint64_t instances_ = 0;  // lines the body may hold (blank lines aside)
  size_t scanned_;
  uint64_t lines_ = 0;
  bool in_line_ = false;
};

// The bytes of a PLY from `in`, read in pieces so that pipes, FIFOs and
// process substitutions work as files do. The header is parsed as soon as it
// has arrived, so input that is not a PLY stops the read at once; the body is
// not read past where its header says it ends (BodyEnd; trailing binary
// padding is ignored unread); and nothing is read past
// options.max_input_bytes.
Result<Bytes> ReadPlyBytes(std::istream& in, const std::string& name,
                           const PlyReadOptions& options, uint64_t size_hint) {
  constexpr size_t kPiece = size_t{1} << 16;
  // One byte past the limit proves the input exceeds it.
  uint64_t stop = options.max_input_bytes == UINT64_MAX ? UINT64_MAX : options.max_input_bytes + 1;
  Bytes data;
  if (size_hint > 0) {  // a hint only: capped by what a vector can hold (a 32-bit size_t)
    data.reserve(static_cast<size_t>(std::min<uint64_t>({size_hint, stop, data.max_size()})));
  }
  std::optional<BodyEnd> body;
  while (data.size() < stop) {
    const size_t old = data.size();
    const size_t n = static_cast<size_t>(std::min<uint64_t>(kPiece, stop - old));
    data.resize(old + n);
    in.read(reinterpret_cast<char*>(data.data() + old), static_cast<std::streamsize>(n));
    const size_t got = static_cast<size_t>(in.gcount());
    data.resize(old + got);
    if (!body) {
      Result<PlyHeader> h = ParsePlyHeader(data, options.max_header_bytes);
      if (h.ok()) {
        body.emplace(*h);
        stop = std::min(stop, body->max_bytes());
      } else if (h.status().code() != ErrorCode::kTruncated) {
        return h.status().WithContext(name);  // not a PLY, or a bad header: stop reading now
      }
    }
    if (body && body->Over(data)) break;
    if (got < n) {
      if (in.bad()) return Status(ErrorCode::kIoError, "cannot read " + name);
      break;  // end of input
    }
  }
  if (data.size() > options.max_input_bytes) {
    return Status(ErrorCode::kLimitExceeded,
                  name + ": more than " + std::to_string(options.max_input_bytes) +
                      " bytes of PLY input (PlyReadOptions::max_input_bytes)");
  }
  return data;
}

Result<PointCloud> ReadFrom(std::istream& in, const std::string& name,
                            const PlyReadOptions& options, uint64_t size_hint,
                            const ply_internal::NormalEstimation* estimation) {
  CSRBF_ASSIGN_OR_RETURN(Bytes bytes, ReadPlyBytes(in, name, options, size_hint));
  auto r = ReadUnguarded(bytes, options, estimation);
  if (!r.ok()) return r.status().WithContext(name);
  return r;
}

}  // namespace

namespace ply_internal {

Result<PointCloud> Read(ByteView data, const PlyReadOptions& options,
                        const NormalEstimation* estimation) {
  return ReadUnguarded(data, options, estimation);
}

Result<PointCloud> ReadStream(std::istream& in, const std::string& name,
                              const PlyReadOptions& options, const NormalEstimation* estimation) {
  return ReadFrom(in, name, options, 0, estimation);
}

Result<PointCloud> ReadFile(const std::string& path, const PlyReadOptions& options,
                            const NormalEstimation* estimation) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) {
    return Status(ErrorCode::kIoError, path + ": is a directory, not a PLY file");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status(ErrorCode::kIoError,
                  "cannot open " + path + (errno ? std::string(": ") + std::strerror(errno) : ""));
  }
  // A regular file's size avoids regrowing the buffer; pipes and devices
  // (no size) are read the same way, in pieces.
  uint64_t hint = 0;
  if (std::filesystem::is_regular_file(st)) {
    const uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec) hint = size;
  }
  return ReadFrom(in, path, options, hint, estimation);
}

}  // namespace ply_internal

Result<PointCloud> ReadPlyAsGiven(ByteView data, const PlyReadOptions& options) {
  return GuardApi("ReadPlyAsGiven", [&] { return ply_internal::Read(data, options, nullptr); });
}

Result<PointCloud> ReadPlyFileAsGiven(const std::string& path, const PlyReadOptions& options) {
  return GuardApi("ReadPlyFileAsGiven",
                  [&] { return ply_internal::ReadFile(path, options, nullptr); });
}

Result<PointCloud> ReadPlyStreamAsGiven(std::istream& in, const std::string& name,
                                        const PlyReadOptions& options) {
  return GuardApi("ReadPlyStreamAsGiven",
                  [&] { return ply_internal::ReadStream(in, name, options, nullptr); });
}

}  // namespace csrbf
