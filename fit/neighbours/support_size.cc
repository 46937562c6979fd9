// sigma_rec = 4/3 * mean distance to the 10th nearest neighbour
// (support_size.h), from a kd-tree's exact k-nearest search. Decoder side
// (module csrbf_neighbours): csrbf-info reports the decoded points' figure.
#include "csrbf/support_size.h"

#include <cmath>
#include <string>
#include <vector>

#include "fit/neighbours/kd_tree.h"
#include "fit/neighbours/kd_tenth_neighbour.h"
#include "fit/neighbours/support_size_rule.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

constexpr size_t kK = kSupportSizeNeighbour + 1;  // the query point itself is counted too

}  // namespace

std::vector<double> support_internal::KdTreeTenthNeighbourSquaredDistances(
    std::span<const Vec3> points, size_t stride) {
  const KdTree index(points, 16);
  uint32_t idx[kK];
  double d2[kK];
  std::vector<double> out;
  out.reserve((points.size() + stride - 1) / stride);
  for (size_t i = 0; i < points.size(); i += stride) {
    const size_t found = index.Knn(points[i], kK, idx, d2);
    out.push_back(found > 0 ? d2[found - 1] : 0.0);
  }
  return out;
}

Result<double> support_internal::SupportSizeFrom(std::span<const Vec3> points,
                                                 const TenthNeighbourSearch& search) {
  if (points.size() < kK) {
    return Status(ErrorCode::kInvalidArgument,
                  "support size: need at least " + std::to_string(kK) + " points, got " +
                      std::to_string(points.size()));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) ||
        !std::isfinite(points[i].z)) {
      return Status(ErrorCode::kInvalidArgument,
                    "support size: non-finite point at index " + std::to_string(i));
    }
  }
  const size_t stride = (points.size() + kSupportSizeMaxQueries - 1) / kSupportSizeMaxQueries;
  const std::vector<double> d2 = search(points, stride);
  const size_t queries = d2.size();
  // Summed in input order.
  double sum = 0;
  for (double d : d2) sum += std::sqrt(d);
  const double sigma = kSupportSizeFactor * (sum / static_cast<double>(queries));
  if (!(sigma > 0)) {
    return Status(ErrorCode::kInvalidArgument, "support size: points coincide, sigma_rec = 0");
  }
  return sigma;
}

Result<double> RecommendedSupportSize(std::span<const Vec3> points) {
  return GuardApi("RecommendedSupportSize", [&] {
    return support_internal::SupportSizeFrom(points,
                                             support_internal::KdTreeTenthNeighbourSquaredDistances);
  });
}

}  // namespace csrbf
