#include "wasm/decoder_session.h"

#include <cstdio>
#include <utility>

#include "csrbf/container.h"
#include "csrbf/header.h"

namespace csrbf::web {
namespace {

// A flat JSON object writer: keys are fixed ASCII words, values numbers or
// fixed ASCII words, so nothing needs escaping.
class Json {
 public:
  void Key(const char* key) {
    out_ += first_ ? "" : ",";
    first_ = false;
    out_ += '"';
    out_ += key;
    out_ += "\":";
  }
  void Number(const char* key, double v) {
    Key(key);
    AppendNumber(v);
  }
  void Text(const char* key, std::string_view v) {
    Key(key);
    out_ += '"';
    out_ += v;
    out_ += '"';
  }
  void Triple(const char* key, const Vec3& v) {
    Key(key);
    out_ += '[';
    AppendNumber(v.x);
    out_ += ',';
    AppendNumber(v.y);
    out_ += ',';
    AppendNumber(v.z);
    out_ += ']';
  }
  void Open(const char* key) {
    Key(key);
    out_ += '{';
    first_ = true;
  }
  void Close() {
    out_ += '}';
    first_ = false;
  }
  std::string Finish() { return "{" + out_ + "}"; }

 private:
  void AppendNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out_ += buf;
  }
  std::string out_;
  bool first_ = true;
};

// csrbf-info's names for the streams (tools/csrbf_info.cc).
const char* StreamKey(ChunkTag t) {
  if (t == kTagHead) return "header";
  if (t == kTagPositions) return "positions";
  if (t == kTagNormals) return "normals";
  if (t == kTagHalvings) return "halvings";
  if (t == kTagCoefficients) return "coefficients";
  if (t == kTagMeta) return "meta";
  return nullptr;
}

std::string_view NormalSchemeName(NormalScheme s) {
  switch (s) {
    case NormalScheme::kPaper: return "paper";
    case NormalScheme::kOctahedral: return "octahedral";
    case NormalScheme::kPredicted: return "predicted";
  }
  return "unknown";
}

}  // namespace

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
  Json j;
  j.Text("format_version", std::to_string(kFormatMajor) + "." + std::to_string(file.format_minor));
  j.Text("kernel", KernelName(h.kernel));
  j.Number("points", h.point_count);
  j.Number("centers", h.center_count);
  j.Number("sigma", h.sigma);
  j.Number("delta", h.delta);
  j.Number("position_bits", h.position_bits);
  j.Number("normal_bits", h.normal_bits);
  j.Text("position_scheme", h.position_scheme == PositionScheme::kSet ? "set" : "paper");
  j.Text("normal_scheme", NormalSchemeName(h.normal_scheme));
  j.Text("coefficient_mode", CoefficientModeName(h.coefficient_mode));
  j.Number("coefficient_bits", h.coefficient_bits);
  j.Number("ppm_order", h.ppm_order);
  j.Text("offsurface_rule", h.offsurface_rule == OffSurfaceRule::kUniform ? "uniform" : "halvings");
  j.Triple("bbox_min", h.bbox_min);
  j.Triple("bbox_extent", h.bbox_extent);
  j.Number("file_bytes", double(file.file_bytes));
  j.Number("bits_per_point", per_point(double(file.file_bytes)));
  j.Open("streams");
  for (const ChunkSize& c : file.chunks) {
    const char* key = StreamKey(c.tag);
    if (!key) continue;
    j.Open(key);
    j.Number("bytes", c.payload_bytes);
    j.Number("bits_per_point", per_point(c.payload_bytes));
    j.Close();
  }
  j.Close();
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
