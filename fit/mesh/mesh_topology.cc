// AnalyzeMesh: edge incidences through one sort of directed half-edges, and
// components through union-find over triangles sharing an edge.
#include <algorithm>
#include <numeric>
#include <string>

#include "csrbf/mesh.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

struct HalfEdge {
  uint32_t a, b;  // undirected key: a < b
  bool forward;   // traversed a -> b by its triangle
  uint32_t triangle;
  bool operator<(const HalfEdge& o) const { return a != o.a ? a < o.a : b < o.b; }
};

uint32_t Root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

Result<MeshTopology> AnalyzeMeshUnguarded(const TriangleMesh& mesh) {
  MeshTopology t;
  const size_t nv = mesh.vertices.size();
  t.triangles = mesh.triangles.size();
  std::vector<uint8_t> used(nv, 0);
  std::vector<HalfEdge> half;
  half.reserve(3 * mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& tri = mesh.triangles[i];
    for (uint32_t v : tri)
      if (v >= nv)
        return Status(ErrorCode::kInvalidArgument,
                      "mesh: triangle " + std::to_string(i) + " indexes vertex " +
                          std::to_string(v) + " of " + std::to_string(nv));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++t.degenerate_triangles;
      continue;
    }
    for (size_t e = 0; e < 3; ++e) {
      uint32_t a = tri[e], b = tri[(e + 1) % 3];
      used[a] = 1;
      half.push_back({std::min(a, b), std::max(a, b), a < b, uint32_t(i)});
    }
  }
  std::sort(half.begin(), half.end());
  std::vector<uint32_t> parent(mesh.triangles.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (auto group = half.begin(); group != half.end();) {
    auto next = group + 1;
    while (next != half.end() && next->a == group->a && next->b == group->b) ++next;
    ++t.edges;
    const auto count = next - group;
    if (count == 1) ++t.boundary_edges;
    if (count >= 3) ++t.nonmanifold_edges;
    if (count == 2 && group->forward == (group + 1)->forward) ++t.misoriented_edges;
    for (auto k = group + 1; k != next; ++k) {
      const uint32_t rk = Root(parent, k->triangle);
      parent[rk] = Root(parent, group->triangle);
    }
    group = next;
  }
  for (size_t v = 0; v < nv; ++v) used[v] ? ++t.vertices : ++t.unreferenced_vertices;
  std::vector<uint8_t> seen_triangle(mesh.triangles.size(), 0);
  for (const HalfEdge& h : half) {
    uint32_t r = Root(parent, h.triangle);
    if (!seen_triangle[r]) {
      seen_triangle[r] = 1;
      ++t.components;
    }
  }
  t.euler_characteristic = int64_t(t.vertices) - int64_t(t.edges) +
                           int64_t(t.triangles - t.degenerate_triangles);
  return t;
}

}  // namespace

Result<MeshTopology> AnalyzeMesh(const TriangleMesh& mesh) {
  return GuardApi("AnalyzeMesh", [&] { return AnalyzeMeshUnguarded(mesh); });
}

}  // namespace csrbf
