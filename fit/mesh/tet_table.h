// The marching-tetrahedra table of the mesher: for each of the six Kuhn
// tetrahedra of a unit cube and each inside/outside pattern of its corners,
// the triangles to emit, each vertex named by the cube edge (pair of cube
// corners, lower corner first) it lies on, wound so that the geometric normal
// points from the inside corners to the outside ones.
//
// Cube corners are numbered c = x + 2y + 4z for offsets x, y, z in {0, 1}.
// Every tetrahedron edge joins a corner p to a corner q with p's offsets <= q's
// on every axis (p is a bit subset of q), so an edge is (lower corner,
// direction q - p in 1..7): the same key from every cube that contains it.
#ifndef CSRBF_FIT_MESH_TET_TABLE_H_
#define CSRBF_FIT_MESH_TET_TABLE_H_

#include <array>
#include <cstdint>

namespace csrbf::mesh_internal {

struct TetEdge {
  uint8_t lo, hi;  // cube corners, lo a bit subset of hi
};

struct TetCase {
  uint8_t triangle_count = 0;  // 0, 1 or 2
  TetEdge edges[2][3] = {};
};

// The six tetrahedra, corners in cube numbering, all sharing corners 0 and 7.
inline constexpr uint8_t kKuhnTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                            {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

// table[t][mask]: bit k of mask set when corner kKuhnTets[t][k] is inside.
using TetTable = std::array<std::array<TetCase, 16>, 6>;
const TetTable& GetTetTable();

}  // namespace csrbf::mesh_internal

#endif  // CSRBF_FIT_MESH_TET_TABLE_H_
