// Exact k nearest neighbours of every point of a set, for the normal
// predictor (spec §9.4.1).
//
// The result is defined by the spec, not by the search: for point i, the k
// points j != i with the smallest d_ij = ((dx * dx + dy * dy) + dz * dz)
// (binary64, dx = p_i.x - p_j.x ...), ties broken by the smaller j, listed
// best first. Two exact searches give that answer:
// - a uniform grid over the bounding box (normal_grid.cc, the fast path):
//   cells of one size h, at most 2N + 8 of them; a query scans rings of cells
//   around its own until the rounded squared gap to the unscanned cells
//   (lowered by a margin far above the rounding error of the cell index) is
//   strictly greater than its k-th best. A query that needs more than
//   kMaxGridRing rings is left to the kd-tree; a set whose fullest cell holds
//   more than kMaxGridCellPoints points, or whose box is degenerate or not
//   finite, goes to the kd-tree whole. So grid work is O(N) with a constant
//   bound per query.
// - a kd-tree (median splits, buckets of up to 16 points) that prunes a
//   subtree only when the rounded squared distance to its box is strictly
//   greater than the current k-th best. Pruning never drops a candidate in
//   either search: rounding is monotone, so a rounded coordinate difference
//   is at least the rounded gap, and so are the squares and their sums.
// Cost: O(N log N) at worst; for distinct points (every decoded set is) a
// kd-tree query touches a few buckets. Many coincident points make queries
// linear. Precondition: every coordinate finite (callers check).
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
// 1 <= k <= 32.
std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k);

// The same rows by the kd-tree alone (for tests).
std::vector<uint32_t> NearestNeighboursKdTree(std::span<const Vec3> positions, int k);

// The grid search: false (nothing written) when the grid does not fit the
// set; otherwise writes every row to out (N * k entries) except those of the
// points listed in *unresolved (ascending), which the caller must fill.
// positions.size() >= 2.
bool GridNeighbours(std::span<const Vec3> positions, int k, uint32_t* out,
                    std::vector<uint32_t>* unresolved);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_
