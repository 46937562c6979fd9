// The mesh decimations the paper compared against (Figure 4), all from VTK:
// vtkQuadricDecimation, vtkQuadricClustering, vtkDecimatePro with topology
// preserved ("decimation") and vtkDecimatePro with topology changes, splitting
// and boundary deletion allowed (its progressive-mesh mode, "progressive").
//
// Built only with CSRBF_HAVE_VTK; without it DecimatorsAvailable() is false
// and Decimate returns kUnsupportedFeature.
//
// The decimated vertices are new points, not a subset of the input, so, as
// the paper did, the CSRBF is fitted on the simplified points themselves; their
// normals are the area-weighted normals of the decimated mesh, each oriented
// to agree with the normal of the nearest input point (VTK's own orientation
// needs a closed mesh; the bunny has holes).
#ifndef CSRBF_TOOLS_BENCH_MESH_DECIMATE_H_
#define CSRBF_TOOLS_BENCH_MESH_DECIMATE_H_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::bench {

enum class Decimator { kQuadricDecimation, kQuadricClustering, kDecimatePro, kProgressive };
inline constexpr Decimator kAllDecimators[] = {Decimator::kQuadricDecimation,
                                               Decimator::kQuadricClustering,
                                               Decimator::kDecimatePro, Decimator::kProgressive};
const char* DecimatorName(Decimator d);  // "quadric decimation", ...

bool DecimatorsAvailable();

struct DecimatedPoints {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // unit, oriented like the nearest input normal
  double seconds = 0;         // VTK time (the filter only)
};

struct DecimatedMesh {
  std::vector<Vec3> vertices;  // only those the triangles use
  std::vector<std::array<uint32_t, 3>> triangles;
  double seconds = 0;          // VTK time (the filter only, all passes)
};

// Decimates the mesh to about `target_vertices` vertices in at most
// `max_passes` runs of the filter: the first with the reduction (or grid
// size) the target suggests, the next ones corrected by the count the
// previous one reached, until within 2% (polygons from clustering are fanned
// into triangles). One pass is what a user running the filter once gets.
Result<DecimatedMesh> DecimateToMesh(Decimator d, std::span<const Vec3> vertices,
                                     std::span<const std::array<uint32_t, 3>> triangles,
                                     uint32_t target_vertices, int max_passes = 6);

// Decimates the mesh (vertices + triangles) to about `target_vertices`
// vertices (the filters take a reduction ratio or a grid size, so a few
// passes adjust it; the result may differ by a few percent) and returns the
// used vertices with normals. `reference_normals` are the input normals.
Result<DecimatedPoints> Decimate(Decimator d, std::span<const Vec3> vertices,
                                 std::span<const std::array<uint32_t, 3>> triangles,
                                 std::span<const Vec3> reference_normals,
                                 uint32_t target_vertices);

// Area-weighted vertex normals of a triangle mesh, each flipped to agree with
// the normal of the nearest point of `reference` (a vertex no triangle uses
// gets the nearest reference normal). Exposed for tests.
std::vector<Vec3> OrientedVertexNormals(std::span<const Vec3> vertices,
                                        std::span<const std::array<uint32_t, 3>> triangles,
                                        std::span<const Vec3> reference,
                                        std::span<const Vec3> reference_normals);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_MESH_DECIMATE_H_
