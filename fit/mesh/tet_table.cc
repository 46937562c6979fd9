#include "fit/mesh/tet_table.h"

#include <cstddef>
#include <utility>

namespace csrbf::mesh_internal {
namespace {

struct Offset {
  int x, y, z;
};
Offset CornerOffset(int c) { return {c & 1, (c >> 1) & 1, (c >> 2) & 1}; }
Offset Sub(Offset a, Offset b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
int Det(Offset a, Offset b, Offset c) {
  return a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
         a.z * (b.x * c.y - b.y * c.x);
}
// Signed volume sign of the tetrahedron corners (o, a, b, c): exact, integer.
int Orient(int o, int a, int b, int c) {
  Offset po = CornerOffset(o);
  return Det(Sub(CornerOffset(a), po), Sub(CornerOffset(b), po), Sub(CornerOffset(c), po));
}
TetEdge Edge(int a, int b) {
  // Kuhn tetrahedron edges are monotone: the smaller number is the bit subset.
  return a < b ? TetEdge{uint8_t(a), uint8_t(b)} : TetEdge{uint8_t(b), uint8_t(a)};
}

// For a triangle on the edges (o,a), (o,b), (o,c) with any positions strictly
// inside those edges, the normal's component along (vertex - o) has the sign
// of Orient(o, a, b, c). So the normal points away from o iff Orient > 0.
TetCase Build(const uint8_t tet[4], unsigned mask) {
  TetCase out;
  int in[4], n_in = 0, ex[4], n_out = 0;
  for (int k = 0; k < 4; ++k) {
    if (mask >> k & 1)
      in[n_in++] = tet[k];
    else
      ex[n_out++] = tet[k];
  }
  if (n_in == 1 || n_in == 3) {
    // One corner o alone on its side; the normal must point away from o when
    // o is inside and toward o when o is outside.
    int o = n_in == 1 ? in[0] : ex[0];
    int* others = n_in == 1 ? ex : in;
    int a = others[0], b = others[1], c = others[2];
    int s = Orient(o, a, b, c);
    if ((n_in == 1) != (s > 0)) std::swap(b, c);
    out.triangle_count = 1;
    out.edges[0][0] = Edge(o, a);
    out.edges[0][1] = Edge(o, b);
    out.edges[0][2] = Edge(o, c);
  } else if (n_in == 2) {
    // Quad on edges (i1,o1) (i1,o2) (i2,o2) (i2,o1), a cycle; triangle
    // ((i1,o1), (i1,o2), (i2,o2)) has normal . (vertex - i1) of the sign of
    // Orient(i1, i2, o1, o2) (barycentric volume s t (1 - u) > 0), and must
    // point away from the inside corner i1.
    int i1 = in[0], i2 = in[1], o1 = ex[0], o2 = ex[1];
    if (Orient(i1, i2, o1, o2) < 0) std::swap(o1, o2);
    out.triangle_count = 2;
    out.edges[0][0] = Edge(i1, o1);
    out.edges[0][1] = Edge(i1, o2);
    out.edges[0][2] = Edge(i2, o2);
    out.edges[1][0] = Edge(i1, o1);
    out.edges[1][1] = Edge(i2, o2);
    out.edges[1][2] = Edge(i2, o1);
  }
  return out;
}

TetTable MakeTable() {
  TetTable t;
  for (size_t k = 0; k < 6; ++k)
    for (unsigned mask = 0; mask < 16; ++mask) t[k][mask] = Build(kKuhnTets[k], mask);
  return t;
}

}  // namespace

const TetTable& GetTetTable() {
  static const TetTable table = MakeTable();
  return table;
}

}  // namespace csrbf::mesh_internal
