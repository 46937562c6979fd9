// spec-independent quality measure (paper §3.2, eq. 5-6); see psnr.h for how
// holes and zero gradients are counted.
#include "csrbf/psnr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace csrbf {

double PsnrFromDistance(double peak, double mean_distance) {
  if (std::isnan(mean_distance) || std::isnan(peak)) return std::numeric_limits<double>::quiet_NaN();
  if (mean_distance == 0.0) return std::numeric_limits<double>::infinity();
  return 20.0 * std::log10(peak / mean_distance);
}

double BoundingBoxDiagonal(std::span<const Vec3> points) {
  if (points.size() < 2) return 0.0;
  const auto [lo, hi] = BoundingBox(points);
  return Norm(hi - lo);
}

QualityReport MeasureQuality(const Implicit& f, std::span<const Vec3> original_points,
                             double peak, std::span<const uint8_t> is_center, int threads,
                             uint64_t max_center_tests) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QualityReport q;
  q.peak = peak;
  q.points = original_points.size();
  const size_t n = original_points.size();
  auto all_nan = [&q, nan] {
    q.psnr_db = q.psnr_between_centers_db = q.psnr_with_penalty_db = nan;
    q.mean_taubin = q.mean_taubin_between_centers = q.mean_with_penalty = nan;
    q.max_taubin = nan;
  };
  if (!is_center.empty() && is_center.size() != n) {
    all_nan();
    return q;
  }
  std::vector<double> values(n);
  std::vector<Vec3> grads(n);
  q.status = f.EvaluateMany(original_points, values, grads, threads, max_center_tests,
                            &q.center_tests);
  if (!q.status.ok()) {
    all_nan();
    return q;
  }

  // Sums in index order so the figure is the same for any thread count.
  double sum = 0, sum_between = 0, sum_penalty = 0;
  for (size_t i = 0; i < n; ++i) {
    const double g = Norm(grads[i]);
    const double t = std::fabs(values[i]) / g;
    bool ok = g > 0.0 && std::isfinite(t);
    if (!ok) {
      if (f.CountCentersInSupport(original_points[i], &q.center_tests) == 0) {
        ++q.holes;
      } else {
        ++q.skipped_zero_gradient;
      }
      sum_penalty += f.NearestCenterDistance(original_points[i], &q.center_tests);
      if (max_center_tests && q.center_tests > max_center_tests) {
        q.status = Status(ErrorCode::kLimitExceeded,
                          "quality: more than " + std::to_string(max_center_tests) +
                              " center tests for " + std::to_string(n) +
                              " points (the points with no surface near them need long searches)");
        all_nan();
        return q;
      }
      continue;
    }
    ++q.evaluated;
    sum += t;
    sum_penalty += t;
    q.max_taubin = std::max(q.max_taubin, t);
    if (is_center.empty() || is_center[i] == 0) {
      ++q.evaluated_between_centers;
      sum_between += t;
    }
  }
  q.mean_taubin = q.evaluated ? sum / static_cast<double>(q.evaluated) : nan;
  q.mean_taubin_between_centers =
      q.evaluated_between_centers ? sum_between / static_cast<double>(q.evaluated_between_centers)
                                  : nan;
  q.mean_with_penalty = n ? sum_penalty / static_cast<double>(n) : nan;
  q.psnr_db = PsnrFromDistance(peak, q.mean_taubin);
  q.psnr_between_centers_db = PsnrFromDistance(peak, q.mean_taubin_between_centers);
  q.psnr_with_penalty_db = PsnrFromDistance(peak, q.mean_with_penalty);
  return q;
}

}  // namespace csrbf
