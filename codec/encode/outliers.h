// Gross outliers of a point set: points so far outside the rest of the data
// that they, not the data, would set the encoder's bounding box (and with it
// the quantization grid of spec §5.2, the normalization of the curvature and
// subsampling stages, and the PSNR peak). One stray point at 1e30 beside a
// unit sphere made every kept point quantize to the same cell.
//
// The test is robust (medians, not the extremes it looks for) and local
// only where it must be:
//  1. The data's own scale s: the largest interquartile range of the three
//     coordinates. The fences are the quartile box widened by kFence * s
//     on every side (Tukey's "far out" fences, taken isotropic so that a
//     flat model's zero thickness does not fence its own points out).
//  2. A point outside the fences is a candidate; it stays data when it is
//     connected to the points inside: a chain of occupied grid cells of size
//     kLink * s (26-neighbourhood) leads from its cell to a cell holding a
//     point inside the fences. A long thin part (a spike, a tail, an arm)
//     is such a chain; a stray point or a stray clump is not.
//  3. The candidates left unconnected form groups (the same chains among
//     themselves); a group is an outlier group when it holds at most
//     kMaxGroupFraction of the input. A larger far group is a part of the
//     data (two objects scanned apart), and stays.
// Cost: three nth_element passes over the coordinates, then work in the
// candidates only (none on every clean model measured).
#ifndef CSRBF_CODEC_ENCODE_OUTLIERS_H_
#define CSRBF_CODEC_ENCODE_OUTLIERS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::encode_internal {

// Fence width, in units of the scale s (the largest interquartile range).
inline constexpr double kOutlierFence = 3.0;
// Grid cell of the connectivity test, in units of s.
inline constexpr double kOutlierLink = 0.1;
// Largest share of the input an unconnected group may hold and still be
// called outliers.
inline constexpr double kOutlierMaxGroupFraction = 0.01;
// Fewer points than this: no statistics, no outliers.
inline constexpr size_t kOutlierMinPoints = 16;

struct OutlierScan {
  std::vector<uint32_t> outliers;  // input indices, ascending
  size_t candidates = 0;           // points outside the fences
  double scale = 0;                // s, input units
  // Largest distance of an outlier from the fence box, input units (0 when
  // there are none).
  double farthest = 0;
};

OutlierScan FindGrossOutliers(std::span<const Vec3> points);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_OUTLIERS_H_
