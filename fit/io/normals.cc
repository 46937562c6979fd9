// Vertex normals from PCA with MST orientation, and the patch for vertices
// that faces do not reach (see normals.h; the face normals are decoder side,
// fit/ply/face_normals.cc).
#include "csrbf/normals.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <utility>

#include "fit/neighbours/kd_tree.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

// Least-variance direction of the points (the PCA normal), unoriented.
Vec3 PcaNormal(std::span<const Vec3> positions, const uint32_t* idx, size_t n) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Vec3& p = positions[idx[k]];
    mean += Eigen::Vector3d(p.x, p.y, p.z);
  }
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Vec3& p = positions[idx[k]];
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d v = es.eigenvectors().col(0);  // eigenvalues ascending
  Vec3 out{v.x(), v.y(), v.z()};
  const double len = Norm(out);
  if (!(len > 0) || !std::isfinite(len)) return {0, 0, 1};
  return (1.0 / len) * out;
}

int ClampK(int k) { return std::clamp(k, 3, 64); }

// Orients normals[i] for i in `subset` by Prim's MST over the symmetric k-NN
// graph restricted to the subset, cost 1 - |n_i . n_j|. Each component's seed
// is its highest-z point, oriented to +z (outward for a closed shape) unless
// `seed_from` says otherwise.
void OrientByMst(std::span<const Vec3> positions, const std::vector<uint32_t>& subset,
                 const std::vector<std::vector<uint32_t>>& adjacency,
                 const std::vector<int32_t>& local_of, std::span<Vec3> normals) {
  const size_t n = subset.size();
  std::vector<uint8_t> done(n, 0);
  // Seeds in decreasing z so every component starts at its top point.
  std::vector<uint32_t> by_z(n);
  for (size_t i = 0; i < n; ++i) by_z[i] = static_cast<uint32_t>(i);
  std::sort(by_z.begin(), by_z.end(), [&](uint32_t a, uint32_t b) {
    const double za = positions[subset[a]].z, zb = positions[subset[b]].z;
    return za != zb ? za > zb : a < b;
  });
  using Item = std::pair<double, std::pair<uint32_t, uint32_t>>;  // cost, (from, to)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (uint32_t seed : by_z) {
    if (done[seed]) continue;
    Vec3& ns = normals[subset[seed]];
    if (ns.z < 0) ns = -1.0 * ns;
    done[seed] = 1;
    auto push = [&](uint32_t from) {
      for (uint32_t g : adjacency[from]) {
        const int32_t to = local_of[g];
        if (to < 0 || done[to]) continue;
        const double c = 1.0 - std::fabs(Dot(normals[subset[from]], normals[g]));
        heap.push({c, {from, static_cast<uint32_t>(to)}});
      }
    };
    push(seed);
    while (!heap.empty()) {
      const auto [cost, edge] = heap.top();
      heap.pop();
      const auto [from, to] = edge;
      if (done[to]) continue;
      done[to] = 1;
      Vec3& nt = normals[subset[to]];
      if (Dot(normals[subset[from]], nt) < 0) nt = -1.0 * nt;
      push(to);
    }
  }
}

Result<std::vector<Vec3>> EstimateNormalsUnguarded(std::span<const Vec3> positions, int k) {
  const size_t n = positions.size();
  if (n < 3) return Status(ErrorCode::kInvalidArgument, "EstimateNormals: needs >= 3 points");
  for (const Vec3& p : positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return Status(ErrorCode::kInvalidArgument, "EstimateNormals: non-finite position");
    }
  }
  const size_t kk = std::min<size_t>(static_cast<size_t>(ClampK(k)), n);
  KdTree tree(positions);
  std::vector<Vec3> normals(n);
  std::vector<std::vector<uint32_t>> adjacency(n);
  std::vector<uint32_t> idx(kk);
  std::vector<double> d2(kk);
  for (size_t i = 0; i < n; ++i) {
    const size_t found = tree.Knn(positions[i], kk, idx.data(), d2.data());
    normals[i] = PcaNormal(positions, idx.data(), found);
    for (size_t q = 0; q < found; ++q) {
      if (idx[q] == i) continue;
      adjacency[i].push_back(idx[q]);
      adjacency[idx[q]].push_back(static_cast<uint32_t>(i));  // symmetric graph
    }
  }
  std::vector<uint32_t> all(n);
  std::vector<int32_t> local_of(n);
  for (size_t i = 0; i < n; ++i) {
    all[i] = static_cast<uint32_t>(i);
    local_of[i] = static_cast<int32_t>(i);
  }
  OrientByMst(positions, all, adjacency, local_of, normals);
  return normals;
}

}  // namespace

Result<std::vector<Vec3>> EstimateNormals(std::span<const Vec3> positions, int k) {
  return GuardApi("EstimateNormals", [&] { return EstimateNormalsUnguarded(positions, k); });
}

size_t PatchMissingNormals(std::span<const Vec3> positions, std::span<const uint8_t> missing,
                           std::span<Vec3> normals, int k) {
  const size_t n = positions.size();
  if (missing.size() != n || normals.size() != n || n < 3) return 0;
  std::vector<uint32_t> subset;
  for (size_t i = 0; i < n; ++i) {
    if (missing[i]) subset.push_back(static_cast<uint32_t>(i));
  }
  if (subset.empty()) return 0;
  const size_t kk = std::min<size_t>(static_cast<size_t>(ClampK(k)), n);
  KdTree tree(positions);
  std::vector<uint32_t> idx(kk);
  std::vector<double> d2(kk);
  std::vector<uint32_t> unresolved;
  std::vector<std::vector<uint32_t>> adjacency(n);
  for (uint32_t v : subset) {
    const size_t found = tree.Knn(positions[v], kk, idx.data(), d2.data());
    Vec3 nv = PcaNormal(positions, idx.data(), found);
    double vote = 0;
    for (size_t q = 0; q < found; ++q) {
      if (!missing[idx[q]]) {
        vote += Dot(nv, normals[idx[q]]);
      } else if (idx[q] != v) {
        adjacency[v].push_back(idx[q]);
        adjacency[idx[q]].push_back(v);
      }
    }
    if (vote < 0) nv = -1.0 * nv;
    normals[v] = nv;
    if (vote == 0) unresolved.push_back(v);
  }
  if (!unresolved.empty()) {
    // Isolated groups of face-less vertices: orient among themselves.
    std::vector<int32_t> local_of(n, -1);
    for (size_t i = 0; i < unresolved.size(); ++i) local_of[unresolved[i]] = static_cast<int32_t>(i);
    OrientByMst(positions, unresolved, adjacency, local_of, normals);
  }
  return subset.size();
}

}  // namespace csrbf
