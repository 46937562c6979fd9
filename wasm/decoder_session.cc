#include "wasm/decoder_session.h"

#include <utility>

#include "csrbf/container.h"
#include "csrbf/header.h"
#include "tools/common/report_fields.h"

namespace csrbf::web {

Result<DecodedModel> DecodeModel(ByteView bytes, uint32_t max_points) {
  if (max_points == 0 || max_points > kSpecMaxPoints)
    return Status(ErrorCode::kInvalidArgument,
                  "maxPoints must be in 1.." + std::to_string(kSpecMaxPoints));
  DecodeOptions options;
  options.limits.max_points = max_points;
  CSRBF_ASSIGN_OR_RETURN(DecodedFile file, DecodeFile(bytes, options));
  CSRBF_ASSIGN_OR_RETURN(Implicit f, file.MakeImplicit());
  std::string info = InfoJson(file);
  return DecodedModel{std::move(file), std::move(f), std::move(info)};
}

std::string InfoJson(const DecodedFile& file) {
  const Header& h = file.header;
  // A file without points has no per-point figures (0, as JSON has no inf).
  auto per_point = [&](double bytes) { return h.point_count ? 8.0 * bytes / h.point_count : 0.0; };
  tools::JsonWriter j;
  tools::WriteHeaderSummary(j, h, file.format_minor);
  tools::WriteHeaderCoding(j, h);
  j.Field("file_bytes", file.file_bytes);
  j.Field("bits_per_point", per_point(double(file.file_bytes)));
  // DecodeFile checked every chunk's CRC-32C (spec §3.5), the optional ones
  // included: a file that decodes has none that fails.
  tools::StreamTotals streams;
  for (const ChunkSize& c : file.chunks) streams.Add(c.tag, c.payload_bytes, true);
  streams.Write(j, h.point_count);
  return j.Finish();
}

Result<WebMesh> MeshModel(const DecodedModel& model, int resolution, uint64_t max_cells,
                          uint64_t max_triangles) {
  MeshOptions options;
  options.resolution = resolution;
  options.max_cells = max_cells;
  options.max_triangles = max_triangles;
  CSRBF_ASSIGN_OR_RETURN(TriangleMesh mesh, ExtractMesh(model.f, model.file.positions, options));
  WebMesh out;
  out.positions.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices)
    out.positions.insert(out.positions.end(), {float(v.x), float(v.y), float(v.z)});
  out.normals.reserve(3 * mesh.normals.size());
  for (const Vec3& v : mesh.normals)
    out.normals.insert(out.normals.end(), {float(v.x), float(v.y), float(v.z)});
  out.indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.indices.insert(out.indices.end(), t.begin(), t.end());
  return out;
}

}  // namespace csrbf::web
