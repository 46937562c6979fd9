// Triangle meshes of generated shapes, built from two primitives: surfaces
// of revolution (rings of vertices along a profile curve, joined ring to
// ring) and parametric grids of vertices. Used by the built-in shapes
// (builtin_shapes.h) so that every generated shape has faces: the reverse
// reference of the exact error and the input of the mesh baselines
// (decimation, Draco's mesh coder), as a scan's mesh is.
//
// Every triangle is wound counter-clockwise seen from the side the caller's
// outward hint points to, so area-weighted face normals (csrbf::FaceNormals)
// point outward. Vertices at the same position (to 1e-9 of the coordinate's
// magnitude) are merged, so patches that share an edge are joined.
#ifndef CSRBF_TOOLS_SHAPE_MESH_H_
#define CSRBF_TOOLS_SHAPE_MESH_H_

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <tuple>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::tools {

// A point of a profile curve in the (r, z) half-plane, r >= 0 the distance
// from the z axis.
struct ProfilePoint {
  double r = 0, z = 0;
};

class ShapeMeshBuilder {
 public:
  // The index of a vertex at p (an existing one within the merge tolerance).
  uint32_t Vertex(const Vec3& p);
  // The triangle (a, b, c), flipped if needed so that its normal agrees with
  // `outward`; degenerate ones (a repeated index) are dropped.
  void Triangle(uint32_t a, uint32_t b, uint32_t c, const Vec3& outward);

  // A grid of rows x cols vertices (grid[i][j]), two triangles per cell;
  // outward(p) is the outward direction near p.
  void Grid(const std::vector<std::vector<Vec3>>& grid,
            const std::function<Vec3(const Vec3&)>& outward);

  // The surface swept by `profile` around the z axis. The profile is
  // resampled along its arc length with the local spacing spacing(s), s the
  // arc length from its start; each resampled point becomes a ring of about
  // 2 pi r / spacing vertices (one vertex where r = 0: a pole), and
  // neighbouring rings are joined by a strip of triangles. `closed`: the
  // profile's end joins its start (a torus). Outward is to the right of the
  // profile's direction in the (r, z) plane, (dz, -dr): walk a sphere's
  // profile from the south pole up, outward is away from the axis.
  void Revolution(std::span<const ProfilePoint> profile, bool closed,
                  const std::function<double(double s)>& spacing);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<uint32_t, 3>>& triangles() const { return triangles_; }

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::array<uint32_t, 3>> triangles_;
  std::map<std::tuple<int64_t, int64_t, int64_t>, uint32_t> index_;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_SHAPE_MESH_H_
