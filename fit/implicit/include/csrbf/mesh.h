// Triangle meshes of the decoded implicit's zero set (module csrbf_mesh,
// decoder side: no Eigen, no nanoflann).
//
// ExtractMesh polygonizes {x : f(x) = 0} of an Implicit over a uniform grid,
// visiting only cells near the data: it starts from the cells around the
// given surface points (where f = 0 by construction of the fit) and follows
// the surface from cell to cell across every cell face the surface crosses
// (continuation), so its work and memory grow with the surface area in cells,
// not with the grid volume.
//
// Sign convention: f < 0 is inside, f > 0 outside. A grid point where f is
// exactly 0 (no center within sigma: f has no support there) or NaN is
// "unsupported": it is never inside, and no triangle is made in a
// tetrahedron that has an unsupported corner, since a sign change there is
// the edge of the data's support (a hole in the scan, or the inside of the
// model farther than sigma from every center), not the surface. So the mesh
// is closed where the surface is closed and well supported (sigma spanning a
// couple of cells or more), and open at holes of the data instead of wrapping
// around the support. Grid points on the grid's outer layer are forced
// outside, so the mesh is closed even where the surface leaves the grid.
//
// Tessellation: every cube is split into the six Kuhn tetrahedra around its
// (0,0,0)-(1,1,1) diagonal (the split is translation invariant, so
// neighbouring cubes cut their shared face along the same diagonal), and each
// tetrahedron is polygonized by marching tetrahedra. There are no ambiguous
// cases; each edge's vertex is created once, keyed by (grid point, edge
// direction), and shared by every triangle that uses the edge. Hence the mesh
// is indexed and 2-manifold, closed (every edge in exactly two triangles)
// away from unsupported regions, with triangles wound counter-clockwise seen from outside (the geometric
// normal points to f > 0). Triangles may be thin; none is degenerate in
// indices.
//
// Vertices: the zero of f along the edge, found by regula falsi (Illinois)
// from the two grid values (refine_vertices), or linear interpolation of them.
// Either way a vertex stays strictly inside its edge (at least 1/1000 of a
// cell from both ends).
//
// Determinism: the output depends only on the inputs (single-threaded, fixed
// visiting order). Thread-compatible: no shared state.
#ifndef CSRBF_MESH_H_
#define CSRBF_MESH_H_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/implicit.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  // Empty, or one unit outward normal (grad f / |grad f|) per vertex; a
  // vertex where grad f vanishes gets the mean of its triangles' normals.
  std::vector<Vec3> normals;
  // Vertex indices, counter-clockwise seen from outside.
  std::vector<std::array<uint32_t, 3>> triangles;
};

struct MeshOptions {
  // Grid cells along the longest side of the surface points' bounding box.
  int resolution = 128;
  // Limits on the work a (possibly hostile) file can cause: cells visited and
  // triangles produced. Past either, ExtractMesh fails with kLimitExceeded.
  // Memory is about 100 bytes per visited cell plus 60 per triangle.
  // max_cells <= 2^27 and max_triangles <= 12 * 2^27 (else kInvalidArgument).
  uint64_t max_cells = uint64_t{1} << 23;
  uint64_t max_triangles = uint64_t{1} << 24;
  // Root-find f = 0 along each edge rather than interpolate linearly.
  bool refine_vertices = true;
  // Fill TriangleMesh::normals from grad f.
  bool compute_normals = true;
};

inline constexpr int kMinMeshResolution = 8;
inline constexpr int kMaxMeshResolution = 2048;

// Meshes the zero set of `f` near `surface_points` (for a decoded file, its
// positions; when empty, f.centers() are used). An empty point set gives an
// empty mesh.
// kInvalidArgument: resolution outside [kMinMeshResolution,
//   kMaxMeshResolution], a non-finite surface point, max_cells or
//   max_triangles of 0.
// kLimitExceeded: more than max_cells cells visited or max_triangles
//   triangles (the message says which and suggests a lower resolution).
Result<TriangleMesh> ExtractMesh(const Implicit& f, std::span<const Vec3> surface_points,
                                 const MeshOptions& options = {});

// Combinatorial facts about a triangle mesh, for checks and reports.
struct MeshTopology {
  uint64_t vertices = 0;          // referenced by at least one triangle
  uint64_t unreferenced_vertices = 0;
  uint64_t edges = 0;             // distinct undirected edges
  uint64_t triangles = 0;
  uint64_t degenerate_triangles = 0;  // a repeated index
  uint64_t boundary_edges = 0;    // in exactly one triangle
  uint64_t nonmanifold_edges = 0; // in three or more triangles
  // Two-triangle edges both triangles traverse in the same direction (the
  // orientation is inconsistent there).
  uint64_t misoriented_edges = 0;
  uint64_t components = 0;        // connected through shared edges
  // V - E + F over the referenced vertices (2 per closed genus-0 component).
  int64_t euler_characteristic = 0;

  bool closed_manifold() const {
    return triangles > 0 && boundary_edges == 0 && nonmanifold_edges == 0 &&
           misoriented_edges == 0 && degenerate_triangles == 0;
  }
};

// kInvalidArgument when a triangle indexes past mesh.vertices.
Result<MeshTopology> AnalyzeMesh(const TriangleMesh& mesh);

// How the writers store vertex coordinates: binary32 (OBJ: 9 significant
// digits) keeps files small; binary64 (OBJ: 17 digits, exact) is for meshes
// whose coordinates binary32 cannot resolve (far from the origin). Normals
// are binary32 either way.
enum class MeshCoordinates : uint8_t { kFloat32, kFloat64 };

// Wavefront OBJ text: "v x y z", "vn" lines when normals are present,
// "f a b c" (1-based; "f a//a b//b c//c" with normals). kInvalidArgument when
// normals has the wrong size or a triangle indexes past the vertices.
Result<Bytes> WriteMeshObj(const TriangleMesh& mesh,
                           MeshCoordinates coordinates = MeshCoordinates::kFloat32);

// PLY with a vertex element (float or double x y z, float [nx ny nz]) and a
// face element (list uchar int vertex_indices), binary little-endian or
// ASCII. `comments` must not contain newlines. Errors as WriteMeshObj.
Result<Bytes> WriteMeshPly(const TriangleMesh& mesh, bool ascii,
                           std::span<const std::string> comments = {},
                           MeshCoordinates coordinates = MeshCoordinates::kFloat32);

}  // namespace csrbf

#endif  // CSRBF_MESH_H_
