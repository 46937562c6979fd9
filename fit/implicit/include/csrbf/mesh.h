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
// Sign convention: f < 0 is inside, f > 0 outside. A grid point is
// "unsupported" where f is NaN, exactly 0 (no center within sigma: f has no
// support there), or where its support weight W (implicit.h: the
// kernel-weighted count of the centers near it) is below
// MeshOptions::min_support_weight. An unsupported point is never inside, and
// no triangle is made in a tetrahedron that has an unsupported corner, since
// a sign change there is the edge of the data's support (a hole in the scan,
// the inside of the model farther than about sigma from every center, the
// far side of an open scan's boundary), not the surface: there f fades to 0
// and its sign is decided by the tails of a few kernels, which on thick
// closed models makes sheets parallel to the surface inside it, and on open
// scans skirts beyond the data's boundary. So the mesh is closed where the
// surface is closed and well supported (sigma spanning a couple of cells or
// more), and open at holes and boundaries of the data instead of wrapping
// around the support. Grid points on the grid's outer layer are forced
// outside, so the mesh is closed even where the surface leaves the grid.
// MeshOptions::coverage_radius (off by default) also drops the triangles
// farther from the surface points than their local spacing allows.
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
  // Limits on the work a (possibly hostile) file can cause, so that the
  // cost is set by the resolution the caller asks for, not by the file:
  // cells visited, triangles produced, and center tests (Implicit: each
  // evaluation of f tests the centers near x, all 2N of them when sigma
  // spans the model). 0, the default, takes the limit from the resolution R
  // (MeshLimitsFor: R^2 times kMeshCellsPerSquare, kMeshTrianglesPerSquare
  // and kMeshCenterTestsPerSquare, each capped). Past a limit ExtractMesh
  // fails with kLimitExceeded and a message naming it. Memory is about 100
  // bytes per visited cell plus 60 per triangle. Explicit limits above the
  // caps (kMaxMeshCells, ...) are kInvalidArgument.
  uint64_t max_cells = 0;
  uint64_t max_triangles = 0;
  uint64_t max_center_tests = 0;
  // Grid points whose support weight W is below this are unsupported (see
  // the top of this file). At the input points of every shared model and
  // generated shape encoded with the defaults W is at least 2.2, so the
  // default 1 (one center's own weight) keeps the surface and removes the
  // fringe sheets (BENCHMARKS.md, "Mesh extraction at the edge of the
  // support"); a file sparser than the encoder writes can lose surface to
  // it. 0 keeps every point with a center within sigma. Must be finite and
  // >= 0.
  double min_support_weight = 1.0;
  // Coverage gate, off by default (0). When > 0, a triangle is kept only
  // where its centroid lies within coverage_radius * s of the surface point
  // nearest to it, s being that point's local spacing: the distance to its
  // coverage_neighbour-th nearest other surface point (at least one grid
  // cell). The surface points sample the true surface at about that
  // spacing, so invented surface farther from them (sheets where f changes
  // sign away from the data, skirts past an open scan's boundary) is cut;
  // where it is cut the mesh is open. It trims only the mesh: f, and so
  // the sheets, stay as the file defines them. Measured on the shared
  // models and generated shapes (BENCHMARKS.md, "Coverage gate"): at 1.5
  // no cut lies on the data's own surface, with up to 1.8 dB less reverse
  // error (cow, teapot), but a closed mesh can open where a bulge is
  // trimmed (spot: 87 boundary edges); at 1 the reverse error falls by up
  // to 6 dB but holes open where the data is sparse (igea, spot, thin,
  // cow). Hence not a default. Must be finite and >= 0; coverage_neighbour
  // in [1, 32].
  double coverage_radius = 0;
  int coverage_neighbour = 4;
  // Root-find f = 0 along each edge rather than interpolate linearly.
  bool refine_vertices = true;
  // Fill TriangleMesh::normals from grad f.
  bool compute_normals = true;
};

inline constexpr int kMinMeshResolution = 8;
inline constexpr int kMaxMeshResolution = 2048;

// The default limits per R^2, chosen by measurement (BENCHMARKS.md, "Work
// limits": the 7 models of ../shared/data encoded with csrbf-enc's defaults,
// meshed at R = 128): they use at most 9.4 R^2 cells, 22 R^2 triangles and
// 24,000 R^2 center tests (about 88 R^2 evaluations of 160-280 tests); encoded
// at beta 4, up to 167,000 R^2 center tests (the bunny). The center-test limit
// is at most about 30 s of CPU at R = 128 (sigma spanning a 20,000-point
// model: 4.3e9 tests in 29 s; spot at beta 4: 2.1e9 in 10 s).
inline constexpr uint64_t kMeshCellsPerSquare = 64;
inline constexpr uint64_t kMeshTrianglesPerSquare = 64;
inline constexpr uint64_t kMeshCenterTestsPerSquare = uint64_t{1} << 18;
// The largest limits (also the caps of the defaults).
inline constexpr uint64_t kMaxMeshCells = uint64_t{1} << 27;
inline constexpr uint64_t kMaxMeshTriangles = 12 * kMaxMeshCells;
inline constexpr uint64_t kMaxMeshCenterTests = uint64_t{1} << 44;

// The limits ExtractMesh applies for `options` (its zeros replaced by the
// defaults for its resolution).
struct MeshLimits {
  uint64_t cells = 0;
  uint64_t triangles = 0;
  uint64_t center_tests = 0;
};
MeshLimits MeshLimitsFor(const MeshOptions& options);

// What an extraction cost, for reports and tests.
struct MeshWork {
  uint64_t cells = 0;         // cells visited
  uint64_t evaluations = 0;   // evaluations of f (and grad f)
  uint64_t center_tests = 0;  // centers tested by those evaluations
};

// Meshes the zero set of `f` near `surface_points` (for a decoded file, its
// positions; when empty, f.centers() are used). An empty point set gives an
// empty mesh. `work` (may be null) receives what the extraction cost, also
// when it fails.
// kInvalidArgument: resolution outside [kMinMeshResolution,
//   kMaxMeshResolution], a non-finite surface point, a limit above its cap.
// kLimitExceeded: a limit of MeshLimitsFor(options) passed (the message
//   says which, and what to change).
// kOutOfMemory: the system ran out of memory.
Result<TriangleMesh> ExtractMesh(const Implicit& f, std::span<const Vec3> surface_points,
                                 const MeshOptions& options = {}, MeshWork* work = nullptr);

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
