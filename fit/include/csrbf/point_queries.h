// Queries on point sets: the distinct positions, and the nearest point to
// each of a list of queries, exactly (module csrbf_neighbours, decoder side:
// the fitter merges coincident points with them, and the tools measure a
// decoded file's points: csrbf-info's D1/D2 and its match of original points
// to decoded ones). Thread-compatible; the same answers on every run.
#ifndef CSRBF_POINT_QUERIES_H_
#define CSRBF_POINT_QUERIES_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Indices of the first occurrence of each distinct position (exact binary64
// equality), in increasing order. Coincident centers make Phi singular; run
// this before fitting.
std::vector<uint32_t> UniquePointIndices(std::span<const Vec3> positions);

struct NearestPoint {
  uint32_t index = 0;             // into `points`; one of the nearest when several tie
  double squared_distance = 0.0;  // SquaredDistance(query, points[index])
};

// One entry per query, in order. kInvalidArgument when `points` is empty, has
// more than 2^32 - 1 points, or a query or point is not finite.
Result<std::vector<NearestPoint>> NearestPoints(std::span<const Vec3> queries,
                                                std::span<const Vec3> points);

}  // namespace csrbf

#endif  // CSRBF_POINT_QUERIES_H_
