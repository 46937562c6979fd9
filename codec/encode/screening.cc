// Input screening (pipeline.h, ScreenInput): gross outliers and inverted
// normals, found before anything is derived from the input's extent or
// from the side its normals face.
#include <utility>

#include "codec/encode/orientation.h"
#include "codec/encode/outliers.h"
#include "codec/encode/pipeline.h"
#include "csrbf/psnr.h"

namespace csrbf::encode_internal {

ScreenedInput ScreenInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                          const EncodeOptions& opt, EncodeReport* rep) {
  if (opt.progress) opt.progress("screening", kProgressScreening);
  const auto t0 = Clock::now();
  ScreenedInput in;
  in.positions = positions;
  in.normals = normals;
  const OutlierScan scan = FindGrossOutliers(positions);
  rep->outliers = static_cast<uint32_t>(scan.outliers.size());
  rep->outlier_distance = scan.farthest;
  if (!scan.outliers.empty()) {
    // The inliers, in input order; with the outliers kept, only the PSNR
    // peak comes from them.
    std::vector<Vec3> p, n;
    p.reserve(positions.size() - scan.outliers.size());
    n.reserve(p.capacity());
    size_t next = 0;
    for (size_t i = 0; i < positions.size(); ++i) {
      if (next < scan.outliers.size() && scan.outliers[next] == i) {
        ++next;
        continue;
      }
      p.push_back(positions[i]);
      n.push_back(normals[i]);
    }
    in.psnr_peak = BoundingBoxDiagonal(p);
    if (opt.remove_outliers) {
      rep->outliers_removed = true;
      in.owned_positions = std::move(p);
      in.owned_normals = std::move(n);
      in.positions = in.owned_positions;
      in.normals = in.owned_normals;
    }
  } else {
    in.psnr_peak = BoundingBoxDiagonal(positions);
  }
  // Orientation on what will be encoded (an outlier kept would be the
  // extreme point of many directions; its normal says nothing).
  rep->normal_orientation = OutwardScore(in.positions, in.normals);
  rep->normals_inverted = rep->normal_orientation <= kInvertedScore;
  if (rep->normals_inverted && opt.fix_inverted_normals) {
    if (in.owned_normals.empty()) in.owned_normals.assign(in.normals.begin(), in.normals.end());
    for (Vec3& v : in.owned_normals) v = -1.0 * v;
    in.normals = in.owned_normals;
    rep->normals_flipped = true;
  }
  rep->t_screening = Since(t0);
  return in;
}

}  // namespace csrbf::encode_internal
