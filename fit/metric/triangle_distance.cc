// Closest point on a triangle by Voronoi regions (see triangle_distance.h).
//
// With ab = b - a, ac = c - a and the dot products d1..d6 of ab and ac with
// p - a, p - b and p - c, each feature's region is a sign test:
//   vertex a: d1 <= 0 and d2 <= 0 (p is behind both edges leaving a);
//   vertex b: d3 >= 0 and d4 <= d3; vertex c: d6 >= 0 and d5 <= d6;
//   edge ab: the signed area vc = d1 d4 - d3 d2 <= 0 with p between a and b
//   along ab (d1 >= 0 >= d3); edges ac (vb) and bc (va) alike;
//   otherwise the face, whose barycentric coordinates are va, vb, vc over
//   their sum (all three >= 0 there).
// Vertices are tested before edges and edges before the face, so a point on
// a region boundary gets the lower-dimensional feature (the same point).
#include "fit/metric/triangle_distance.h"

#include <algorithm>

namespace csrbf::metric_internal {

Vec3 ClosestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = Dot(ab, ab);
  if (!(len2 > 0)) return a;
  const double t = std::clamp(Dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

namespace {

// A triangle whose area is negligible against its edge lengths: the face
// formula would divide by (nearly) zero, so the edges answer instead.
bool IsDegenerate(const Vec3& ab, const Vec3& ac) {
  const Vec3 n = Cross(ab, ac);
  const double n2 = Dot(n, n);
  return !(n2 > 1e-24 * Dot(ab, ab) * Dot(ac, ac));
}

Vec3 ClosestOnEdges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 best = ClosestPointOnSegment(p, a, b);
  for (const Vec3& q : {ClosestPointOnSegment(p, b, c), ClosestPointOnSegment(p, c, a)}) {
    if (SquaredDistance(p, q) < SquaredDistance(p, best)) best = q;
  }
  return best;
}

}  // namespace

Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  if (IsDegenerate(ab, ac)) return ClosestOnEdges(p, a, b, c);

  const Vec3 ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;

  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;

  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return b + w * (c - b);
  }

  const double inv = 1.0 / (va + vb + vc);
  return a + (vb * inv) * ab + (vc * inv) * ac;
}

}  // namespace csrbf::metric_internal
