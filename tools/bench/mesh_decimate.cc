#include "tools/bench/mesh_decimate.h"

#include <chrono>
#include <cmath>

#include "fit/neighbours/kd_tree.h"

#ifdef CSRBF_HAVE_VTK
#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkDecimatePro.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>
#include <vtkQuadricDecimation.h>
#include <vtkSmartPointer.h>
#include <vtkTriangle.h>
#endif

namespace csrbf::bench {

const char* DecimatorName(Decimator d) {
  switch (d) {
    case Decimator::kQuadricDecimation: return "quadric decimation";
    case Decimator::kQuadricClustering: return "quadric clustering";
    case Decimator::kDecimatePro: return "decimation";
    case Decimator::kProgressive: return "progressive decimation";
  }
  return "?";
}

std::vector<Vec3> OrientedVertexNormals(std::span<const Vec3> vertices,
                                        std::span<const std::array<uint32_t, 3>> triangles,
                                        std::span<const Vec3> reference,
                                        std::span<const Vec3> reference_normals) {
  std::vector<Vec3> n(vertices.size());
  for (const auto& t : triangles) {
    if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size()) continue;
    // The cross product's length is twice the area: area weighting for free.
    const Vec3 c = Cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]);
    for (uint32_t v : t) n[v] = n[v] + c;
  }
  KdTree tree(reference);
  for (size_t i = 0; i < vertices.size(); ++i) {
    uint32_t k = 0;
    double d2 = 0;
    const bool found = tree.Knn(vertices[i], 1, &k, &d2) == 1;
    const Vec3 ref = found ? reference_normals[k] : Vec3{0, 0, 1};
    const double len = Norm(n[i]);
    if (!(len > 0)) {
      n[i] = ref;
      continue;
    }
    n[i] = (1.0 / len) * n[i];
    if (Dot(n[i], ref) < 0) n[i] = -1.0 * n[i];
  }
  return n;
}

#ifndef CSRBF_HAVE_VTK

bool DecimatorsAvailable() { return false; }

Result<DecimatedMesh> DecimateToMesh(Decimator, std::span<const Vec3>,
                                     std::span<const std::array<uint32_t, 3>>, uint32_t, int) {
  return Status(ErrorCode::kUnsupportedFeature, "csrbf-bench was built without VTK");
}

#else

bool DecimatorsAvailable() { return true; }

namespace {

vtkSmartPointer<vtkPolyData> ToPolyData(std::span<const Vec3> v,
                                        std::span<const std::array<uint32_t, 3>> tris) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(v.size()));
  for (size_t i = 0; i < v.size(); ++i) pts->SetPoint(vtkIdType(i), v[i].x, v[i].y, v[i].z);
  vtkNew<vtkCellArray> cells;
  for (const auto& t : tris) {
    if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) continue;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const vtkIdType ids[3] = {vtkIdType(t[0]), vtkIdType(t[1]), vtkIdType(t[2])};
    cells->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  return pd;
}

// One filter pass with `param` (a reduction in [0, 1), or a grid size for
// clustering); returns the cleaned output (unused points removed).
vtkSmartPointer<vtkPolyData> RunFilter(Decimator d, vtkPolyData* in, double param) {
  vtkSmartPointer<vtkPolyDataAlgorithm> f;
  switch (d) {
    case Decimator::kQuadricDecimation: {
      auto q = vtkSmartPointer<vtkQuadricDecimation>::New();
      q->SetTargetReduction(param);
      f = q;
      break;
    }
    case Decimator::kQuadricClustering: {
      auto q = vtkSmartPointer<vtkQuadricClustering>::New();
      const int div = std::max(2, int(std::lround(param)));
      q->SetNumberOfDivisions(div, div, div);
      q->AutoAdjustNumberOfDivisionsOff();
      f = q;
      break;
    }
    case Decimator::kDecimatePro:
    case Decimator::kProgressive: {
      auto q = vtkSmartPointer<vtkDecimatePro>::New();
      q->SetTargetReduction(param);
      if (d == Decimator::kDecimatePro) {
        q->PreserveTopologyOn();
        q->SplittingOff();
        q->BoundaryVertexDeletionOff();
      } else {
        q->PreserveTopologyOff();
        q->SplittingOn();
        q->BoundaryVertexDeletionOn();
        q->SetMaximumError(VTK_DOUBLE_MAX);
      }
      f = q;
      break;
    }
  }
  f->SetInputData(in);
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(f->GetOutputPort());
  clean->PointMergingOff();
  clean->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(clean->GetOutput());
  return out;
}

}  // namespace

Result<DecimatedMesh> DecimateToMesh(Decimator d, std::span<const Vec3> vertices,
                                     std::span<const std::array<uint32_t, 3>> triangles,
                                     uint32_t target_vertices, int max_passes) {
  if (triangles.empty())
    return Status(ErrorCode::kInvalidArgument, "decimation needs a mesh (the input has no faces)");
  auto in = ToPolyData(vertices, triangles);
  const double n = double(vertices.size());
  const double goal = double(target_vertices);
  const auto t0 = std::chrono::steady_clock::now();
  // Initial guess: vertex count scales with 1 - reduction, or with div^2
  // (clustering puts about one vertex per surface cell).
  double param = d == Decimator::kQuadricClustering ? 2.0 * std::sqrt(goal) : 1.0 - goal / n;
  vtkSmartPointer<vtkPolyData> best;
  double best_err = 1e300;
  for (int pass = 0; pass < std::max(1, max_passes); ++pass) {
    if (d != Decimator::kQuadricClustering) param = std::min(0.999, std::max(0.0, param));
    auto out = RunFilter(d, in, param);
    const double got = double(out->GetNumberOfPoints());
    const double err = std::fabs(got - goal) / goal;
    if (err < best_err) {
      best_err = err;
      best = out;
    }
    if (err < 0.02 || got == 0) break;
    if (d == Decimator::kQuadricClustering) param *= std::sqrt(goal / got);
    else param = 1.0 - (1.0 - param) * goal / got;
  }
  DecimatedMesh r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!best || best->GetNumberOfPoints() == 0)
    return Status(ErrorCode::kNumericalFailure, std::string(DecimatorName(d)) + " produced no points");
  r.vertices.resize(size_t(best->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < best->GetNumberOfPoints(); ++i) {
    double p[3];
    best->GetPoint(i, p);
    r.vertices[size_t(i)] = {p[0], p[1], p[2]};
  }
  vtkCellArray* polys = best->GetPolys();
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  while (polys->GetNextCell(ids)) {
    // Polygons from clustering may have more than 3 vertices: fan them.
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
      r.triangles.push_back(
          {uint32_t(ids->GetId(0)), uint32_t(ids->GetId(k)), uint32_t(ids->GetId(k + 1))});
  }
  return r;
}

#endif  // CSRBF_HAVE_VTK

Result<DecimatedPoints> Decimate(Decimator d, std::span<const Vec3> vertices,
                                 std::span<const std::array<uint32_t, 3>> triangles,
                                 std::span<const Vec3> reference_normals,
                                 uint32_t target_vertices) {
  CSRBF_ASSIGN_OR_RETURN(DecimatedMesh mesh, DecimateToMesh(d, vertices, triangles, target_vertices));
  DecimatedPoints r;
  r.seconds = mesh.seconds;
  r.normals = OrientedVertexNormals(mesh.vertices, mesh.triangles, vertices, reference_normals);
  r.positions = std::move(mesh.vertices);
  return r;
}

}  // namespace csrbf::bench
