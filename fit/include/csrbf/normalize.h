// Normalized coordinates for the encoder's algorithms (algorithms.md §1 step
// 1): lengths such as the curvature epsilon, alpha and beta mean the same on
// every model when the bounding-box diagonal is 1.
//
//   q = (p - origin) * scale,   p = origin + q / scale
//
// origin is the bounding-box minimum and scale = 1 / diagonal (1 when the
// diagonal is 0), so the normalized box is [0, e] with |e| = 1. The header
// stores what the decoder needs in model units; this transform never enters
// the file.
#ifndef CSRBF_NORMALIZE_H_
#define CSRBF_NORMALIZE_H_

#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf {

struct NormalizeTransform {
  Vec3 origin;
  double scale = 1;
  Vec3 Apply(const Vec3& p) const { return scale * (p - origin); }
  Vec3 Invert(const Vec3& q) const { return origin + (1.0 / scale) * q; }
  double ApplyLength(double l) const { return l * scale; }
  double InvertLength(double l) const { return l / scale; }
};

// The transform for a point set (identity for an empty set).
NormalizeTransform ComputeNormalization(std::span<const Vec3> points);

// Applies t to every point.
std::vector<Vec3> ApplyNormalization(const NormalizeTransform& t, std::span<const Vec3> points);

}  // namespace csrbf

#endif  // CSRBF_NORMALIZE_H_
