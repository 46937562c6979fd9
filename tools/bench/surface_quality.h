// Every quality figure of one decoded surface against its input, with the
// library's own metric code (csrbf/exact_error.h), for a .csrbf file and for
// a triangle mesh alike (a decoded Draco mesh), so that the two are measured
// the same way:
//  - the paper's PSNR (eq. 5, Taubin distance at every input point; .csrbf
//    only);
//  - the exact forward error (every input point to the surface), reverse
//    error (area-uniform samples of the surface to the input's faces, or to
//    its points with normals when it has none), symmetric figure and
//    Hausdorff distance;
//  - the topology of the surface's mesh: for a .csrbf the mesh
//    csrbf-dec --mesh extracts at the same resolution (linear vertices; the
//    topology is the same as with refined ones), for a mesh the mesh itself.
// A mesh has no field: its forward distances are the exact point-to-triangle
// distances (ExactErrorReport::forward_mesh_only counts them all).
#ifndef CSRBF_TOOLS_BENCH_SURFACE_QUALITY_H_
#define CSRBF_TOOLS_BENCH_SURFACE_QUALITY_H_

#include "csrbf/bytes.h"
#include "csrbf/exact_error.h"
#include "csrbf/mesh.h"
#include "csrbf/status.h"

namespace csrbf::bench {

struct SurfaceQuality {
  double paper_psnr_db = 0;  // NaN for a mesh
  uint64_t holes = 0;        // input points with no center within sigma (.csrbf)
  ExactErrorReport exact;
  MeshTopology topology;
  double decode_cpu_s = 0;   // .csrbf: DecodeFile + MakeImplicit, best of 3
  double metric_cpu_s = 0;   // mesh extraction + exact error, all threads
};

// `options.peak` should be the input's bounding-box diagonal (0: computed
// from reference.points).
Result<SurfaceQuality> MeasureCsrbf(ByteView file, const ReferenceSurface& reference,
                                    const ExactErrorOptions& options);
Result<SurfaceQuality> MeasureMesh(const TriangleMesh& mesh, const ReferenceSurface& reference,
                                   const ExactErrorOptions& options);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_SURFACE_QUALITY_H_
