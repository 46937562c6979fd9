// OBJ and PLY output of a TriangleMesh.
#include <cstdio>
#include <cstring>
#include <string>

#include "csrbf/mesh.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

Status CheckMesh(const TriangleMesh& mesh) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size())
    return Status(ErrorCode::kInvalidArgument,
                  "mesh: " + std::to_string(mesh.normals.size()) + " normals for " +
                      std::to_string(mesh.vertices.size()) + " vertices");
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (uint32_t v : mesh.triangles[i])
      if (v >= mesh.vertices.size())
        return Status(ErrorCode::kInvalidArgument,
                      "mesh: triangle " + std::to_string(i) + " indexes vertex " +
                          std::to_string(v) + " of " + std::to_string(mesh.vertices.size()));
  return Status::Ok();
}

void Append(Bytes& out, std::string_view s) { out.insert(out.end(), s.begin(), s.end()); }

template <typename T>
void AppendLe(Bytes& out, T v) {
  // Little-endian by construction, independent of the host.
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  uint64_t bits = 0;
  std::memcpy(&bits, raw, sizeof(T));
  for (size_t i = 0; i < sizeof(T); ++i) out.push_back(uint8_t(bits >> (8 * i)));
}

Result<Bytes> WriteMeshObjUnguarded(const TriangleMesh& mesh, MeshCoordinates coordinates) {
  CSRBF_RETURN_IF_ERROR(CheckMesh(mesh));
  Bytes out;
  out.reserve(mesh.vertices.size() * 40 + mesh.triangles.size() * 24);
  Append(out, "# csrbf mesh: " + std::to_string(mesh.vertices.size()) + " vertices, " +
                  std::to_string(mesh.triangles.size()) + " triangles\n");
  char line[128];
  const char* vertex_format =
      coordinates == MeshCoordinates::kFloat64 ? "v %.17g %.17g %.17g\n" : "v %.9g %.9g %.9g\n";
  for (const Vec3& v : mesh.vertices) {
    int n = std::snprintf(line, sizeof line, vertex_format, v.x, v.y, v.z);
    Append(out, std::string_view(line, size_t(n)));
  }
  for (const Vec3& v : mesh.normals) {
    int n = std::snprintf(line, sizeof line, "vn %.7g %.7g %.7g\n", v.x, v.y, v.z);
    Append(out, std::string_view(line, size_t(n)));
  }
  const bool normals = !mesh.normals.empty();
  for (const auto& t : mesh.triangles) {
    unsigned a = t[0] + 1u, b = t[1] + 1u, c = t[2] + 1u;
    int n = normals ? std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c)
                    : std::snprintf(line, sizeof line, "f %u %u %u\n", a, b, c);
    Append(out, std::string_view(line, size_t(n)));
  }
  return out;
}

}  // namespace

Result<Bytes> WriteMeshObj(const TriangleMesh& mesh, MeshCoordinates coordinates) {
  return GuardApi("WriteMeshObj", [&] { return WriteMeshObjUnguarded(mesh, coordinates); });
}

namespace {

Result<Bytes> WriteMeshPlyUnguarded(const TriangleMesh& mesh, bool ascii,
                                    std::span<const std::string> comments,
                                    MeshCoordinates coordinates) {
  CSRBF_RETURN_IF_ERROR(CheckMesh(mesh));
  for (const std::string& c : comments)
    if (c.find_first_of("\r\n") != std::string::npos)
      return Status(ErrorCode::kInvalidArgument, "mesh: a PLY comment contains a newline");
  const bool normals = !mesh.normals.empty();
  std::string header = "ply\nformat ";
  header += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  for (const std::string& c : comments) header += "comment " + c + "\n";
  header += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  const bool wide = coordinates == MeshCoordinates::kFloat64;
  header += wide ? "property double x\nproperty double y\nproperty double z\n"
                 : "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  header += "property list uchar int vertex_indices\nend_header\n";
  Bytes out;
  Append(out, header);
  char line[160];
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    // Coordinates as written (rounded to binary32 unless wide).
    const double x[3] = {wide ? v.x : double(float(v.x)), wide ? v.y : double(float(v.y)),
                         wide ? v.z : double(float(v.z))};
    if (ascii) {
      int n = wide ? std::snprintf(line, sizeof line, "%.17g %.17g %.17g", x[0], x[1], x[2])
                   : std::snprintf(line, sizeof line, "%.9g %.9g %.9g", x[0], x[1], x[2]);
      Append(out, std::string_view(line, size_t(n)));
    } else {
      for (double c : x) {
        if (wide) AppendLe(out, c);
        else AppendLe(out, float(c));
      }
    }
    if (normals) {
      const float nv[3] = {float(mesh.normals[i].x), float(mesh.normals[i].y),
                           float(mesh.normals[i].z)};
      if (ascii) {
        int n = std::snprintf(line, sizeof line, " %.9g %.9g %.9g", nv[0], nv[1], nv[2]);
        Append(out, std::string_view(line, size_t(n)));
      } else {
        for (float c : nv) AppendLe(out, c);
      }
    }
    if (ascii) Append(out, "\n");
  }
  for (const auto& t : mesh.triangles) {
    if (ascii) {
      int n = std::snprintf(line, sizeof line, "3 %u %u %u\n", t[0], t[1], t[2]);
      Append(out, std::string_view(line, size_t(n)));
    } else {
      out.push_back(3);
      for (uint32_t v : t) AppendLe(out, int32_t(v));
    }
  }
  return out;
}

}  // namespace

Result<Bytes> WriteMeshPly(const TriangleMesh& mesh, bool ascii,
                           std::span<const std::string> comments, MeshCoordinates coordinates) {
  return GuardApi("WriteMeshPly",
                  [&] { return WriteMeshPlyUnguarded(mesh, ascii, comments, coordinates); });
}

}  // namespace csrbf
