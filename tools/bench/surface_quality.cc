#include "tools/bench/surface_quality.h"

#include <algorithm>
#include <cmath>

#include "csrbf/decoder.h"
#include "csrbf/psnr.h"
#include "tools/bench/cpu_time.h"

namespace csrbf::bench {

Result<SurfaceQuality> MeasureCsrbf(ByteView file, const ReferenceSurface& reference,
                                    const ExactErrorOptions& options) {
  SurfaceQuality q;
  q.decode_cpu_s = 1e300;
  Result<DecodedFile> decoded = Status(ErrorCode::kInvalidArgument, "");
  Result<Implicit> f = Status(ErrorCode::kInvalidArgument, "");
  for (int run = 0; run < 3; ++run) {
    const double t0 = ProcessCpuSeconds();
    decoded = DecodeFile(file);
    if (!decoded.ok()) return decoded.status();
    f = decoded->MakeImplicit();
    if (!f.ok()) return f.status();
    q.decode_cpu_s = std::min(q.decode_cpu_s, ProcessCpuSeconds() - t0);
  }
  const double peak = options.peak > 0 ? options.peak : BoundingBoxDiagonal(reference.points);
  const QualityReport paper = MeasureQuality(*f, reference.points, peak);
  q.paper_psnr_db = paper.psnr_db;
  q.holes = paper.holes;
  const double t0 = ProcessCpuSeconds();
  // As the Implicit overload of MeasureExactError extracts it, kept here for
  // its topology.
  MeshOptions mo;
  mo.resolution = options.mesh_resolution;
  mo.refine_vertices = false;
  mo.compute_normals = false;
  CSRBF_ASSIGN_OR_RETURN(TriangleMesh mesh, ExtractMesh(*f, decoded->positions, mo));
  CSRBF_ASSIGN_OR_RETURN(q.topology, AnalyzeMesh(mesh));
  CSRBF_ASSIGN_OR_RETURN(q.exact, MeasureExactError(FieldOf(*f), mesh, reference, options));
  q.exact.mesh_resolution = options.mesh_resolution;
  q.metric_cpu_s = ProcessCpuSeconds() - t0;
  return q;
}

Result<SurfaceQuality> MeasureMesh(const TriangleMesh& mesh, const ReferenceSurface& reference,
                                   const ExactErrorOptions& options) {
  SurfaceQuality q;
  q.paper_psnr_db = std::nan("");
  const double t0 = ProcessCpuSeconds();
  CSRBF_ASSIGN_OR_RETURN(q.topology, AnalyzeMesh(mesh));
  // No field: every projection fails at once and each distance is the exact
  // one to the triangles.
  const ScalarField none = [](const Vec3&, double*, Vec3*) { return false; };
  CSRBF_ASSIGN_OR_RETURN(q.exact, MeasureExactError(none, mesh, reference, options));
  q.metric_cpu_s = ProcessCpuSeconds() - t0;
  return q;
}

}  // namespace csrbf::bench
