// Which way the input normals face. The encoder's implicit is positive on
// the side the normals point to (spec §5.3: off-surface centers at +delta n
// carry +delta), so normals that point into the object give an inside-out
// function: a mesh facing inward, "inside" tests answered backwards.
//
// The test looks where the answer is known: at the extremes of the point
// set. In every direction d the points farthest along d lie on the convex
// hull, visible from outside, and there an outward normal has n . d > 0:
// for a closed surface exactly, for an open one (a face scan, a car body
// with open panels) wherever the extreme is on the surface's outer side,
// while a rim seen edge-on gives n . d ~ 0 and votes little. The score is
// the mean over kOrientationDirections directions (a Fibonacci sphere) of
// the mean n . d over the kOrientationExtremes most extreme points: near +1
// for outward normals, near -1 for inverted ones, near 0 when the
// orientation is mixed (which flipping would not mend).
#ifndef CSRBF_CODEC_ENCODE_ORIENTATION_H_
#define CSRBF_CODEC_ENCODE_ORIENTATION_H_

#include <cstddef>
#include <span>

#include "csrbf/vec3.h"

namespace csrbf::encode_internal {

inline constexpr int kOrientationDirections = 64;
inline constexpr size_t kOrientationExtremes = 8;
// A score at or below this is "clearly inverted": every shared model scores
// above +0.4 with its own normals (BENCHMARKS.md, input screening).
inline constexpr double kInvertedScore = -0.4;

// The score in [-1, 1] (0 for an empty input). Normals need not be unit;
// zero normals vote 0. O(n * kOrientationDirections).
double OutwardScore(std::span<const Vec3> points, std::span<const Vec3> normals);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_ORIENTATION_H_
