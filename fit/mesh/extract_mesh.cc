// ExtractMesh: sparse marching tetrahedra by continuation (see mesh.h).
//
// Grid: cell edge h = max(bbox longest side, sigma) / resolution; the
// bounding box of the surface points padded by kPadCells cells on every side.
// Grid points are (i, j, k) in [0, n]^3 at origin + h * index.
//
// Keys (all fit in 64 bits since n <= kMaxMeshResolution + 2 * kPadCells + 1):
//   grid point  g = (k * (ny + 1) + j) * (nx + 1) + i
//   cell        c = (k * ny + j) * nx + i
//   edge        e = g(lower end) * 7 + direction - 1   (direction 1..7 as a
//               corner bit mask, tet_table.h)
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "csrbf/mesh.h"
#include "fit/mesh/flat_hash.h"
#include "fit/mesh/surface_coverage.h"
#include "format/api_guard.h"
#include "fit/mesh/tet_table.h"

namespace csrbf {
namespace {

using mesh_internal::FlatHash;
using mesh_internal::GetTetTable;
using mesh_internal::kKuhnTets;
using mesh_internal::TetCase;

// Cells of margin around the points' bounding box: the zero set bulges a
// little past the outermost points, and the outer layer is forced outside.
constexpr int kPadCells = 3;
// Interpolation parameters are kept in [kMinT, 1 - kMinT] so that no vertex
// lands on a grid point (which would make zero-area triangles).
constexpr double kMinT = 1e-3;
// Regula falsi steps per edge vertex: enough for ~1e-6 of a cell on smooth f.
constexpr int kRootIterations = 12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

uint64_t DerivedLimit(uint64_t given, uint64_t per_square, int resolution, uint64_t cap) {
  if (given) return given;
  const uint64_t r = uint64_t(resolution);
  return std::min(cap, per_square * r * r);
}

class Mesher {
 public:
  Mesher(const Implicit& f, const MeshOptions& o, MeshWork* work)
      : f_(f), options_(o), limits_(MeshLimitsFor(o)), work_(work) {}

  Result<TriangleMesh> Run(std::span<const Vec3> points) {
    CSRBF_RETURN_IF_ERROR(SetUpGrid(points));
    if (options_.coverage_radius > 0) coverage_.emplace(points, options_.coverage_neighbour, h_);
    CSRBF_RETURN_IF_ERROR(Seed(points));
    for (size_t q = 0; q < queue_.size(); ++q) {
      CSRBF_RETURN_IF_ERROR(ProcessCell(queue_[q]));
      CSRBF_RETURN_IF_ERROR(CheckTests());
    }
    DropUncoveredVertices();
    CSRBF_RETURN_IF_ERROR(FinishVertices());
    return std::move(mesh_);
  }

 private:
  // Counts one evaluation of f. False once the center-test limit is passed:
  // every further evaluation is then skipped (NaN), so the overshoot is one
  // evaluation; the caller's next CheckTests reports it.
  bool CountEvaluation() {
    if (work_->center_tests > limits_.center_tests) return false;
    ++work_->evaluations;
    return true;
  }
  // f at x, counted.
  double Value(const Vec3& x) {
    return CountEvaluation() ? f_.Value(x, &work_->center_tests) : kNaN;
  }
  // f at a grid point, counted, or NaN where the point is unsupported: f
  // exactly 0, or a support weight below the option's.
  double SupportedValue(const Vec3& x) {
    if (!CountEvaluation()) return kNaN;
    double weight;
    const double v = f_.ValueAndSupportWeight(x, &weight, &work_->center_tests);
    return v == 0 || weight < options_.min_support_weight ? kNaN : v;
  }

  Status CheckTests() const {
    if (work_->center_tests <= limits_.center_tests) return Status::Ok();
    const uint64_t per = work_->center_tests / std::max<uint64_t>(work_->evaluations, 1);
    // The limit follows the resolution as the work does, so a lower
    // resolution does not help; what the file costs per cell is the point.
    return Status(ErrorCode::kLimitExceeded,
                  "mesh: more than " + std::to_string(limits_.center_tests) +
                      " center tests at resolution " + std::to_string(options_.resolution) + " (" +
                      std::to_string(work_->evaluations) + " evaluations of f in " +
                      std::to_string(work_->cells) + " cells, each testing about " +
                      std::to_string(per) + " of the " + std::to_string(f_.size()) +
                      " centers; a sigma as large as the model tests them all): raise "
                      "MeshOptions::max_center_tests to mesh it anyway");
  }

  Status SetUpGrid(std::span<const Vec3> points) {
    const auto [lo, hi] = BoundingBox(points);
    double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, f_.sigma()});
    h_ = longest / options_.resolution;
    if (!(h_ > 0) || !std::isfinite(h_))
      return Status(ErrorCode::kInvalidArgument, "mesh: the surface points span no finite box");
    for (int a = 0; a < 3; ++a) {
      origin_[a] = lo[a] - kPadCells * h_;
      double cells = std::ceil((hi[a] - lo[a]) / h_);
      n_[a] = int(std::min(cells, double(options_.resolution))) + 2 * kPadCells;
    }
    return Status::Ok();
  }

  uint64_t CellKey(int i, int j, int k) const {
    return (uint64_t(k) * uint64_t(n_[1]) + uint64_t(j)) * uint64_t(n_[0]) + uint64_t(i);
  }
  uint64_t PointKey(int i, int j, int k) const {
    return (uint64_t(k) * uint64_t(n_[1] + 1) + uint64_t(j)) * uint64_t(n_[0] + 1) + uint64_t(i);
  }
  Vec3 PointPosition(int i, int j, int k) const {
    return {origin_.x + h_ * double(i), origin_.y + h_ * double(j), origin_.z + h_ * double(k)};
  }

  Status Visit(int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) return Status::Ok();
    if (!visited_.FindOrInsert(CellKey(i, j, k), 0).second) return Status::Ok();
    if (queue_.size() >= limits_.cells)
      return Status(ErrorCode::kLimitExceeded,
                    "mesh: more than " + std::to_string(limits_.cells) +
                        " cells near the surface at resolution " +
                        std::to_string(options_.resolution) +
                        "; use a lower resolution (or raise MeshOptions::max_cells)");
    queue_.push_back({i, j, k});
    work_->cells = queue_.size();
    return Status::Ok();
  }

  // The cells around each point (27 each): f vanishes at the surface
  // centers, so every component of the zero set passes through one of them.
  Status Seed(std::span<const Vec3> points) {
    for (const Vec3& p : points) {
      int c[3];
      for (int a = 0; a < 3; ++a) {
        double u = std::floor((p[a] - origin_[a]) / h_);
        c[a] = int(std::clamp(u, 0.0, double(n_[a] - 1)));
      }
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
            CSRBF_RETURN_IF_ERROR(Visit(c[0] + di, c[1] + dj, c[2] + dk));
    }
    return Status::Ok();
  }

  // f at a grid point, cached; NaN where it is unsupported (SupportedValue)
  // and for a NaN f. The outer layer is forced outside (>= 0).
  double PointValue(int i, int j, int k) {
    auto [index, inserted] = point_index_.FindOrInsert(PointKey(i, j, k), uint32_t(values_.size()));
    if (!inserted) return values_[index];
    double v = SupportedValue(PointPosition(i, j, k));
    if (i == 0 || j == 0 || k == 0 || i == n_[0] || j == n_[1] || k == n_[2]) v = std::fabs(v);
    values_.push_back(v);
    return v;
  }

  // The vertex on the cube edge (lo, hi) of cell (i, j, k): created once.
  uint32_t EdgeVertex(const int cell[3], int lo, int hi, const double value[8]) {
    int gi = cell[0] + (lo & 1), gj = cell[1] + (lo >> 1 & 1), gk = cell[2] + (lo >> 2 & 1);
    uint64_t key = PointKey(gi, gj, gk) * 7 + uint64_t((hi ^ lo) - 1);
    auto [index, inserted] = edge_index_.FindOrInsert(key, uint32_t(mesh_.vertices.size()));
    if (!inserted) return index;
    // Computed from the lower end, so the vertex does not depend on which
    // cell created it.
    int d = hi ^ lo;
    Vec3 a = PointPosition(gi, gj, gk);
    Vec3 step{(d & 1) ? h_ : 0.0, (d & 2) ? h_ : 0.0, (d & 4) ? h_ : 0.0};
    double t = options_.refine_vertices ? EdgeRoot(a, step, value[lo], value[hi])
                                        : value[lo] / (value[lo] - value[hi]);
    if (!(t >= kMinT)) t = kMinT;
    if (!(t <= 1 - kMinT)) t = 1 - kMinT;
    mesh_.vertices.push_back(a + t * step);
    return index;
  }

  // The zero of f on the segment a + t * step, t in [0, 1], where f(a) = va
  // and f(a + step) = vb have opposite inside-ness: regula falsi with the
  // Illinois modification (superlinear, never leaves the bracket). f is far
  // from linear across a cell when sigma spans only a few cells, and linear
  // interpolation alone then gives a visibly jagged mesh.
  double EdgeRoot(const Vec3& a, const Vec3& step, double va, double vb) {
    double t0 = 0, t1 = 1;
    int side = 0;
    for (int it = 0; it < kRootIterations; ++it) {
      double t = (t0 * vb - t1 * va) / (vb - va);
      if (!(t > t0 && t < t1)) t = 0.5 * (t0 + t1);
      double v = Value(a + t * step);
      if (std::isnan(v)) v = 0;  // no support inside the edge: outside
      if ((v < 0) == (va < 0)) {
        t0 = t, va = v;
        if (side == -1) vb *= 0.5;
        side = -1;
      } else {
        t1 = t, vb = v;
        if (side == 1) va *= 0.5;
        side = 1;
      }
      if (t1 - t0 < 1e-6) break;
    }
    return (t0 * vb - t1 * va) / (vb - va);
  }

  Status ProcessCell(const std::array<int, 3>& c) {
    const int cell[3] = {c[0], c[1], c[2]};
    double value[8];
    int inside = 0, unsupported = 0;
    for (int corner = 0; corner < 8; ++corner) {
      value[corner] = PointValue(cell[0] + (corner & 1), cell[1] + (corner >> 1 & 1),
                                 cell[2] + (corner >> 2 & 1));
      if (value[corner] < 0) inside |= 1 << corner;
      if (std::isnan(value[corner])) unsupported |= 1 << corner;
    }
    if (inside == 0 || inside == 0xff) return Status::Ok();
    const auto& table = GetTetTable();
    for (size_t t = 0; t < 6; ++t) {
      unsigned mask = 0;
      int lacking = 0;
      for (int k = 0; k < 4; ++k) {
        if (inside >> kKuhnTets[t][k] & 1) mask |= 1u << k;
        if (unsupported >> kKuhnTets[t][k] & 1) lacking = 1;
      }
      // An inside corner next to an unsupported one is where the data's
      // support ends (a hole in the scan, or the inside beyond sigma), not
      // the surface: leave the mesh open there rather than wrap the support.
      if (lacking) continue;
      const TetCase& tc = table[t][mask];
      for (int tri = 0; tri < tc.triangle_count; ++tri) {
        std::array<uint32_t, 3> v;
        for (size_t e = 0; e < 3; ++e)
          v[e] = EdgeVertex(cell, tc.edges[tri][e].lo, tc.edges[tri][e].hi, value);
        if (coverage_ && !Covered(v)) continue;
        mesh_.triangles.push_back(v);
      }
    }
    if (mesh_.triangles.size() > limits_.triangles)
      return Status(ErrorCode::kLimitExceeded,
                    "mesh: more than " + std::to_string(limits_.triangles) +
                        " triangles at resolution " + std::to_string(options_.resolution) +
                        "; use a lower resolution (or raise MeshOptions::max_triangles)");
    // The surface crosses a face iff its supported corners differ in sign;
    // the neighbour behind it holds the other half of those triangles' edges.
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        int face_in = 0, face_out = 0;
        for (int corner = 0; corner < 8; ++corner) {
          if ((corner >> axis & 1) != side) continue;
          face_in += inside >> corner & 1;
          face_out += !(inside >> corner & 1) && !(unsupported >> corner & 1);
        }
        if (face_in == 0 || face_out == 0) continue;
        int n[3] = {cell[0], cell[1], cell[2]};
        n[axis] += side ? 1 : -1;
        CSRBF_RETURN_IF_ERROR(Visit(n[0], n[1], n[2]));
      }
    }
    return Status::Ok();
  }

  // The coverage gate (mesh.h): the triangle's centroid within
  // coverage_radius local spacings of its nearest surface point.
  bool Covered(const std::array<uint32_t, 3>& t) {
    const Vec3 centroid =
        (1.0 / 3) * (mesh_.vertices[t[0]] + mesh_.vertices[t[1]] + mesh_.vertices[t[2]]);
    return coverage_->Ratio(centroid, &work_->center_tests) <= options_.coverage_radius;
  }

  // The vertices of dropped triangles only: removed, the rest renumbered in
  // order.
  void DropUncoveredVertices() {
    if (!coverage_) return;
    std::vector<uint32_t> index(mesh_.vertices.size(), 0);
    for (const auto& t : mesh_.triangles)
      for (uint32_t v : t) index[v] = 1;
    uint32_t kept = 0;
    for (size_t i = 0; i < index.size(); ++i) {
      if (!index[i]) continue;
      mesh_.vertices[kept] = mesh_.vertices[i];
      index[i] = kept++;
    }
    mesh_.vertices.resize(kept);
    for (auto& t : mesh_.triangles)
      for (uint32_t& v : t) v = index[v];
  }

  Status FinishVertices() {
    if (!options_.compute_normals) return Status::Ok();
    mesh_.normals.assign(mesh_.vertices.size(), Vec3{});
    std::vector<uint8_t> from_faces(mesh_.vertices.size(), 0);
    for (size_t i = 0; i < mesh_.vertices.size(); ++i) {
      Vec3 g;
      ++work_->evaluations;
      f_.ValueAndGradient(mesh_.vertices[i], &g, &work_->center_tests);
      CSRBF_RETURN_IF_ERROR(CheckTests());
      double len = Norm(g);
      if (len > 0 && std::isfinite(len))
        mesh_.normals[i] = (1.0 / len) * g;
      else
        from_faces[i] = 1;
    }
    // Rare fallback (grad f = 0): area-weighted triangle normals.
    for (const auto& t : mesh_.triangles) {
      Vec3 n = Cross(mesh_.vertices[t[1]] - mesh_.vertices[t[0]],
                     mesh_.vertices[t[2]] - mesh_.vertices[t[0]]);
      for (uint32_t v : t)
        if (from_faces[v]) mesh_.normals[v] = mesh_.normals[v] + n;
    }
    for (size_t i = 0; i < mesh_.vertices.size(); ++i) {
      if (!from_faces[i]) continue;
      double len = Norm(mesh_.normals[i]);
      mesh_.normals[i] = len > 0 ? (1.0 / len) * mesh_.normals[i] : Vec3{0, 0, 1};
    }
    return Status::Ok();
  }

  const Implicit& f_;
  const MeshOptions& options_;
  const MeshLimits limits_;
  MeshWork* work_;
  Vec3 origin_;
  double h_ = 1;
  int n_[3] = {1, 1, 1};  // cells per axis
  FlatHash visited_{4096}, point_index_{4096}, edge_index_{4096};
  std::vector<std::array<int, 3>> queue_;
  std::vector<double> values_;
  std::optional<mesh_internal::SurfaceCoverage> coverage_;
  TriangleMesh mesh_;
};

}  // namespace

MeshLimits MeshLimitsFor(const MeshOptions& o) {
  return {DerivedLimit(o.max_cells, kMeshCellsPerSquare, o.resolution, kMaxMeshCells),
          DerivedLimit(o.max_triangles, kMeshTrianglesPerSquare, o.resolution, kMaxMeshTriangles),
          DerivedLimit(o.max_center_tests, kMeshCenterTestsPerSquare, o.resolution,
                       kMaxMeshCenterTests)};
}

Result<TriangleMesh> ExtractMesh(const Implicit& f, std::span<const Vec3> surface_points,
                                 const MeshOptions& options, MeshWork* work) {
  MeshWork ignored;
  if (!work) work = &ignored;
  *work = MeshWork{};
  if (options.resolution < kMinMeshResolution || options.resolution > kMaxMeshResolution)
    return Status(ErrorCode::kInvalidArgument,
                  "mesh: resolution " + std::to_string(options.resolution) + " is outside [" +
                      std::to_string(kMinMeshResolution) + ", " +
                      std::to_string(kMaxMeshResolution) + "]");
  if (options.max_cells > kMaxMeshCells || options.max_triangles > kMaxMeshTriangles ||
      options.max_center_tests > kMaxMeshCenterTests)
    return Status(ErrorCode::kInvalidArgument, "mesh: a work limit is above its cap");
  if (!(options.min_support_weight >= 0) || !std::isfinite(options.min_support_weight))
    return Status(ErrorCode::kInvalidArgument,
                  "mesh: min_support_weight must be finite and >= 0");
  if (!(options.coverage_radius >= 0) || !std::isfinite(options.coverage_radius))
    return Status(ErrorCode::kInvalidArgument, "mesh: coverage_radius must be finite and >= 0");
  if (options.coverage_neighbour < 1 || options.coverage_neighbour > 32)
    return Status(ErrorCode::kInvalidArgument, "mesh: coverage_neighbour must be in [1, 32]");
  if (surface_points.empty()) surface_points = f.centers();
  if (surface_points.empty()) return TriangleMesh{};
  for (const Vec3& p : surface_points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status(ErrorCode::kInvalidArgument, "mesh: a surface point is not finite");
  return GuardApi("ExtractMesh", [&] {
    Mesher m(f, options, work);
    return m.Run(surface_points);
  });
}

}  // namespace csrbf
