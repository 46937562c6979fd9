// PLY output: one vertex element, x y z [nx ny nz] [extra...] (see ply.h).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "csrbf/ply.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

bool HasBadChar(std::string_view s, bool names) {
  for (char c : s) {
    if (c == '\n' || c == '\r' || c == '\0') return true;
    if (names && (c == ' ' || c == '\t')) return true;
  }
  return names && s.empty();
}

void AppendText(Bytes* out, std::string_view s) { out->insert(out->end(), s.begin(), s.end()); }

// One value: exact for every type (ASCII integers via %.0f of an integral
// double after the range clamp; floats with round-trip digits).
void AppendValue(Bytes* out, PlyFormat format, PlyScalarType t, double v) {
  if (format == PlyFormat::kAscii) {
    char buf[40];
    switch (t) {
      case PlyScalarType::kFloat32:
        std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
        break;
      case PlyScalarType::kFloat64:
        std::snprintf(buf, sizeof buf, "%.17g", v);
        break;
      default:
        std::snprintf(buf, sizeof buf, "%.0f", std::isfinite(v) ? std::trunc(v) : 0.0);
        break;
    }
    AppendText(out, buf);
    return;
  }
  uint8_t b[8];
  size_t n = 0;
  uint64_t u = 0;
  auto clamp_int = [&](double lo, double hi) {
    const double c = std::isfinite(v) ? std::fmin(std::fmax(std::trunc(v), lo), hi) : 0.0;
    return static_cast<int64_t>(c);
  };
  switch (t) {
    case PlyScalarType::kInt8: n = 1; u = static_cast<uint64_t>(clamp_int(-128, 127)); break;
    case PlyScalarType::kUint8: n = 1; u = static_cast<uint64_t>(clamp_int(0, 255)); break;
    case PlyScalarType::kInt16: n = 2; u = static_cast<uint64_t>(clamp_int(-32768, 32767)); break;
    case PlyScalarType::kUint16: n = 2; u = static_cast<uint64_t>(clamp_int(0, 65535)); break;
    case PlyScalarType::kInt32:
      n = 4;
      u = static_cast<uint64_t>(clamp_int(-2147483648.0, 2147483647.0));
      break;
    case PlyScalarType::kUint32: n = 4; u = static_cast<uint64_t>(clamp_int(0, 4294967295.0)); break;
    case PlyScalarType::kFloat32: {
      n = 4;
      const float f = static_cast<float>(v);
      uint32_t w;
      std::memcpy(&w, &f, 4);
      u = w;
      break;
    }
    case PlyScalarType::kFloat64:
      n = 8;
      std::memcpy(&u, &v, 8);
      break;
  }
  for (size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(u >> (8 * i));
  if (format == PlyFormat::kBinaryBigEndian) {
    for (size_t i = 0; i < n; ++i) out->push_back(b[n - 1 - i]);
  } else {
    out->insert(out->end(), b, b + n);
  }
}

Result<Bytes> WritePlyUnguarded(const PointCloud& cloud, const PlyWriteOptions& options) {
  const size_t n = cloud.positions.size();
  const bool normals = options.write_normals && !cloud.normals.empty();
  if (normals && cloud.normals.size() != n) {
    return Status(ErrorCode::kInvalidArgument, "WritePly: normals and positions differ in count");
  }
  if (options.write_extra) {
    for (const PlyProperty& p : cloud.extra) {
      if (p.values.size() != n) {
        return Status(ErrorCode::kInvalidArgument,
                      "WritePly: property " + p.name + " has the wrong number of values");
      }
      if (HasBadChar(p.name, true)) {
        return Status(ErrorCode::kInvalidArgument, "WritePly: bad property name \"" + p.name + "\"");
      }
    }
  }
  for (const auto* list : {&cloud.comments, &options.comments, &cloud.obj_info}) {
    for (const std::string& c : *list) {
      if (HasBadChar(c, false)) {
        return Status(ErrorCode::kInvalidArgument, "WritePly: a comment contains a line break");
      }
    }
  }
  // Positions and normals are written as floating point: an integer type
  // read from a file would truncate unit normals to zero (and positions that
  // were edited since).
  auto floating = [](PlyScalarType t, PlyScalarType fallback) {
    return t == PlyScalarType::kFloat32 || t == PlyScalarType::kFloat64 ? t : fallback;
  };
  const PlyScalarType pos_t = options.positions_as_double
                                  ? PlyScalarType::kFloat64
                                  : floating(cloud.position_type, PlyScalarType::kFloat64);
  const PlyScalarType nor_t = options.positions_as_double
                                  ? PlyScalarType::kFloat64
                                  : floating(cloud.normal_type, PlyScalarType::kFloat32);
  if (options.write_extra) {
    // A name that repeats a written property would make the file unreadable.
    for (size_t k = 0; k < cloud.extra.size(); ++k) {
      const std::string& name = cloud.extra[k].name;
      bool clash = name == "x" || name == "y" || name == "z" ||
                   (normals && (name == "nx" || name == "ny" || name == "nz"));
      for (size_t q = 0; q < k && !clash; ++q) clash = cloud.extra[q].name == name;
      if (clash) {
        return Status(ErrorCode::kInvalidArgument,
                      "WritePly: property name \"" + name + "\" is used twice");
      }
    }
  }

  Bytes out;
  std::string h = "ply\nformat ";
  h += options.format == PlyFormat::kAscii              ? "ascii"
       : options.format == PlyFormat::kBinaryBigEndian ? "binary_big_endian"
                                                        : "binary_little_endian";
  h += " 1.0\n";
  for (const std::string& c : cloud.comments) h += "comment " + c + "\n";
  for (const std::string& c : options.comments) h += "comment " + c + "\n";
  for (const std::string& c : cloud.obj_info) h += "obj_info " + c + "\n";
  h += "element vertex " + std::to_string(n) + "\n";
  for (const char* a : {"x", "y", "z"}) {
    h += "property ";
    h += PlyScalarTypeName(pos_t);
    h += " ";
    h += a;
    h += "\n";
  }
  if (normals) {
    for (const char* a : {"nx", "ny", "nz"}) {
      h += "property ";
      h += PlyScalarTypeName(nor_t);
      h += " ";
      h += a;
      h += "\n";
    }
  }
  if (options.write_extra) {
    for (const PlyProperty& p : cloud.extra) {
      h += "property ";
      h += PlyScalarTypeName(p.type);
      h += " " + p.name + "\n";
    }
  }
  h += "end_header\n";
  AppendText(&out, h);
  const bool ascii = options.format == PlyFormat::kAscii;
  for (size_t i = 0; i < n; ++i) {
    bool first = true;
    auto value = [&](PlyScalarType t, double v) {
      if (ascii && !first) out.push_back(' ');
      first = false;
      AppendValue(&out, options.format, t, v);
    };
    const Vec3& p = cloud.positions[i];
    value(pos_t, p.x);
    value(pos_t, p.y);
    value(pos_t, p.z);
    if (normals) {
      const Vec3& nn = cloud.normals[i];
      value(nor_t, nn.x);
      value(nor_t, nn.y);
      value(nor_t, nn.z);
    }
    if (options.write_extra) {
      for (const PlyProperty& pr : cloud.extra) value(pr.type, pr.values[i]);
    }
    if (ascii) out.push_back('\n');
  }
  return out;
}

}  // namespace

Result<Bytes> WritePly(const PointCloud& cloud, const PlyWriteOptions& options) {
  return GuardApi("WritePly", [&] { return WritePlyUnguarded(cloud, options); });
}

namespace {

Status WritePlyFileUnguarded(const std::string& path, const PointCloud& cloud,
                    const PlyWriteOptions& options) {
  CSRBF_ASSIGN_OR_RETURN(Bytes bytes, WritePly(cloud, options));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Status(ErrorCode::kIoError, "cannot create " + path);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) return Status(ErrorCode::kIoError, "cannot write " + path);
  return Status::Ok();
}

}  // namespace

Status WritePlyFile(const std::string& path, const PointCloud& cloud,
                    const PlyWriteOptions& options) {
  return GuardApi("WritePlyFile", [&] { return WritePlyFileUnguarded(path, cloud, options); });
}

}  // namespace csrbf
