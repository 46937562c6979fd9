// Exact closest points on segments and triangles (decoder side, module
// csrbf_metric). Internal header.
//
// ClosestPointOnTriangle classifies p by the Voronoi regions of the triangle's
// features (three vertices, three edges, the face) using dot products of
// edge vectors, and returns the closest point of the closed triangle: exact
// up to binary64 rounding, no iteration. A degenerate triangle (zero area:
// repeated or collinear vertices) is treated as the union of its three
// edges, so every input has an answer. Pure functions, thread-safe.
#ifndef CSRBF_FIT_METRIC_TRIANGLE_DISTANCE_H_
#define CSRBF_FIT_METRIC_TRIANGLE_DISTANCE_H_

#include "csrbf/vec3.h"

namespace csrbf::metric_internal {

// The point of segment [a, b] closest to p (a when a == b).
Vec3 ClosestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

// The point of triangle (a, b, c) closest to p.
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// |p - ClosestPointOnTriangle(p, a, b, c)|^2.
inline double SquaredDistanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                        const Vec3& c) {
  return SquaredDistance(p, ClosestPointOnTriangle(p, a, b, c));
}

}  // namespace csrbf::metric_internal

#endif  // CSRBF_FIT_METRIC_TRIANGLE_DISTANCE_H_
