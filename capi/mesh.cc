// Mesh extraction in the C API (csrbf.h, "MESH EXTRACTION"): csrbf::ExtractMesh
// and its TriangleMesh behind an opaque handle.
#include "csrbf/mesh.h"

#include <vector>

#include "capi/capi_internal.h"

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

static_assert(CSRBF_MIN_MESH_RESOLUTION == csrbf::kMinMeshResolution &&
              CSRBF_MAX_MESH_RESOLUTION == csrbf::kMaxMeshResolution);

extern "C" {

csrbf_status csrbf_mesh_extract(const csrbf_implicit* f, const double* surface_points, size_t count,
                                int resolution, csrbf_mesh** out) {
  return csrbf_mesh_extract_advanced(f, surface_points, count, resolution,
                                     csrbf::MeshOptions().min_support_weight, out);
}

csrbf_status csrbf_mesh_extract_advanced(const csrbf_implicit* f, const double* surface_points,
                                         size_t count, int resolution, double min_support_weight,
                                         csrbf_mesh** out) {
  if (out) *out = nullptr;
  return Guarded([&] {
    if (!f) return InvalidArgument("implicit is NULL");
    if (!out) return InvalidArgument("out is NULL");
    if (count > 0 && !surface_points) return InvalidArgument("surface_points is NULL");
    std::vector<csrbf::Vec3> points(count);
    for (size_t i = 0; i < count; ++i)
      points[i] = {surface_points[3 * i], surface_points[3 * i + 1], surface_points[3 * i + 2]};
    csrbf::MeshOptions options;  // the library's work limits; normals on
    options.resolution = resolution;
    options.min_support_weight = min_support_weight;  // ExtractMesh checks it
    auto mesh = csrbf::ExtractMesh(f->implicit, points, options);
    if (!mesh.ok()) return mesh.status();
    *out = new csrbf_mesh{std::move(mesh).value()};
    return csrbf::Status::Ok();
  });
}

size_t csrbf_mesh_vertex_count(const csrbf_mesh* mesh) {
  return mesh ? mesh->mesh.vertices.size() : 0;
}

const double* csrbf_mesh_vertices(const csrbf_mesh* mesh) {
  return mesh ? reinterpret_cast<const double*>(mesh->mesh.vertices.data()) : nullptr;
}

const double* csrbf_mesh_normals(const csrbf_mesh* mesh) {
  return mesh ? reinterpret_cast<const double*>(mesh->mesh.normals.data()) : nullptr;
}

size_t csrbf_mesh_triangle_count(const csrbf_mesh* mesh) {
  return mesh ? mesh->mesh.triangles.size() : 0;
}

const uint32_t* csrbf_mesh_triangles(const csrbf_mesh* mesh) {
  return mesh ? reinterpret_cast<const uint32_t*>(mesh->mesh.triangles.data()) : nullptr;
}

void csrbf_mesh_free(csrbf_mesh* mesh) { delete mesh; }

}  // extern "C"
