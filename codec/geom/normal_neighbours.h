// Exact k nearest neighbours of every point of a set, for the normal
// predictor (spec §9.4.1).
//
// The result is defined by the spec, not by the search: for point i, the k
// points j != i with the smallest d_ij = ((dx * dx + dy * dy) + dz * dz)
// (binary64, dx = p_i.x - p_j.x ...), ties broken by the smaller j, listed
// best first. Two exact searches, both on CellGrid, give that answer:
// - one uniform grid over the bounding box (normal_grid.cc, the fast path):
//   cells of one size h, at most 2N + 8 of them; a query scans rings of cells
//   around its own until the rounded squared gap to the unscanned cells
//   (lowered by a margin far above the rounding error of the cell index) is
//   strictly greater than its k-th best. A query that needs more than
//   kMaxGridRing rings is left to the nested grids; a set whose fullest cell
//   holds more than kMaxGridCellPoints points, whose box is degenerate or not
//   finite, or that has coincident positions goes to them whole. So its work
//   is O(N) with a constant bound per query.
// - nested grids over the distinct positions (normal_neighbours.cc): a grid
//   over their box (the same cells, or at most 5 per axis near the
//   underflow), and one of its own for each cell holding more than
//   kMaxGridCellPoints distinct positions, recursively; one search per
//   distinct position, in rings of cells, skipping a cell or nested grid
//   whose (rounded squared gap, smallest index) is above the current k-th
//   best (d, j).
// Pruning never drops a candidate in either search: rounding is monotone,
// so a rounded coordinate difference is at least the rounded gap, and so
// are the squares and their sums.
// Cost: the fast path's work is O(N); the nested grids' is O(N) per level of
// nesting (each level at most halves a box's extent, and holds only the
// sites of crowded cells), plus, for ties (coincident positions, or equal
// rounded distances: distinct cells can dequantize to one position, and
// squares can underflow to 0), only the winners: coincident points are one
// site, a cell or box tied at the k-th best distance is skipped unless it
// holds a smaller index, and a box seen at one d from the query (its squares
// underflow) is one tie whose points are taken in index order.
// Precondition: every coordinate finite (callers check).
#ifndef CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_
#define CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::geom {

inline constexpr uint32_t kNoNeighbour = 0xFFFFFFFFu;
inline constexpr int kMaxGridRing = 3;
inline constexpr uint32_t kMaxGridCellPoints = 64;

// Row i (k entries, from index i * k) lists the k nearest neighbours of point
// i best first; rows of sets with fewer than k + 1 points end in kNoNeighbour.
// 1 <= k <= 32. `work` (may be null) is increased by the distances computed
// and the grid cells and tree nodes visited (for the resource tests).
std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k,
                                        uint64_t* work = nullptr);

// Row i of such a table.
inline uint32_t* RowOf(uint32_t* rows, uint32_t i, int k) {
  return rows + size_t{i} * static_cast<size_t>(k);  // 1 <= k <= 32
}

// The same rows by the nested grids alone (for tests and benchmarks).
std::vector<uint32_t> NearestNeighboursNested(std::span<const Vec3> positions, int k,
                                              uint64_t* work = nullptr);

// The grid search: false (nothing written) when the grid does not fit the
// set; otherwise writes every row to out (N * k entries) except those of the
// points listed in *unresolved (ascending), which the caller must fill.
// positions.size() >= 2. `work` as above.
// The cell edge of the single grid for a box of extents e holding `points`
// positions: the finest (by bisection) with at most 2 * points + 8 cells; 0
// when an extent is not finite, or every extent is 0 or too small to divide.
double NeighbourGridCell(const double e[3], size_t points);
// A dense-table budget that holds every grid NeighbourGridCell sizes.
uint64_t NeighbourGridDenseCells(size_t points);

bool GridNeighbours(std::span<const Vec3> positions, int k, uint32_t* out,
                    std::vector<uint32_t>* unresolved, uint64_t* work = nullptr);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_
