// sigma_rec = 4/3 * mean distance to the 10th nearest neighbour (support_size.h).
#include "csrbf/support_size.h"

#include <cmath>
#include <string>

#include "fit/io/point_index.h"

namespace csrbf {

Result<double> RecommendedSupportSize(std::span<const Vec3> points) {
  constexpr size_t k = kSupportSizeNeighbour + 1;  // the query point itself is returned too
  if (points.size() < k) {
    return Status(ErrorCode::kInvalidArgument,
                  "support size: need at least " + std::to_string(k) + " points, got " +
                      std::to_string(points.size()));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) ||
        !std::isfinite(points[i].z)) {
      return Status(ErrorCode::kInvalidArgument,
                    "support size: non-finite point at index " + std::to_string(i));
    }
  }
  const fit_internal::PointIndex index(points);
  const size_t stride = (points.size() + kSupportSizeMaxQueries - 1) / kSupportSizeMaxQueries;
  uint32_t idx[k];
  double d2[k];
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < points.size(); i += stride) {
    const size_t found = index.Knn(points[i], k, idx, d2);
    sum += std::sqrt(d2[found - 1]);
    ++count;
  }
  const double sigma = kSupportSizeFactor * (sum / static_cast<double>(count));
  if (!(sigma > 0)) {
    return Status(ErrorCode::kInvalidArgument, "support size: points coincide, sigma_rec = 0");
  }
  return sigma;
}

}  // namespace csrbf
