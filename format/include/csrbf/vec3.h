// The three-component vector the public API speaks in.
//
// A plain aggregate so that public headers need no linear-algebra library;
// fit/ maps it onto Eigen internally. Arithmetic here is ordinary IEEE-754
// binary64 with no fused operations (the build uses -ffp-contract=off), which is
// what spec §5 assumes when it writes these operations.
#ifndef CSRBF_VEC3_H_
#define CSRBF_VEC3_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

namespace csrbf {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }
inline double SquaredDistance(const Vec3& a, const Vec3& b) { return Dot(a - b, a - b); }

// An axis-aligned box, lo <= hi per axis.
struct Box {
  Vec3 lo, hi;
};

// The smallest box holding `points`; both corners are (0, 0, 0) when there
// are none. Starts from the first point and widens with std::min / std::max,
// so a NaN coordinate after the first point leaves the bounds as they were
// (callers that need finite input check it themselves).
inline Box BoundingBox(std::span<const Vec3> points) {
  Box b;
  if (points.empty()) return b;
  b.lo = b.hi = points[0];
  for (const Vec3& p : points) {
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], p[a]);
      b.hi[a] = std::max(b.hi[a], p[a]);
    }
  }
  return b;
}

}  // namespace csrbf

#endif  // CSRBF_VEC3_H_
