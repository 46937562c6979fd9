// Exact k nearest neighbours of every point of a set, for the normal
// predictor (spec §9.4.1).
//
// The result is defined by the spec, not by the search: for point i, the k
// points j != i with the smallest d_ij = ((dx * dx + dy * dy) + dz * dz)
// (binary64, dx = p_i.x - p_j.x ...), ties broken by the smaller j, listed
// best first. The search is a kd-tree (median splits, buckets of up to 16
// points) that starts in the query's own bucket; it prunes a subtree only
// when the rounded squared distance to its splitting plane is strictly
// greater than the current k-th best, which never drops a candidate (the
// rounded differences and sums are monotone), so the answer is exact.
// Cost: O(N log N) to build; for distinct points (every decoded set is) a
// query touches a few buckets. Many coincident points make queries linear.
// Precondition: every coordinate finite (callers check).
#ifndef CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_
#define CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::geom {

inline constexpr uint32_t kNoNeighbour = 0xFFFFFFFFu;

// Row i (k entries, from index i * k) lists the k nearest neighbours of point
// i best first; rows of sets with fewer than k + 1 points end in kNoNeighbour.
// 1 <= k <= 32.
std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k);

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_NORMAL_NEIGHBOURS_H_
