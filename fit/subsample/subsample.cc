// Prioritized subsampling, eq. 9 (subsample.h; algorithms.md §1 step 4).
//
// Neighbour lists within sigma are found once on the original points through a
// uniform grid (self excluded, it is counted separately); removal walks
// the removed point's list, skips dead entries and updates the live ones.
// Distances are recomputed from positions in the same operation order as at
// initialization, so each neighbour's sum loses exactly the term it gained.
#include "csrbf/subsample.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "csrbf/header.h"
#include "csrbf/kernel.h"
#include "csrbf/support_size.h"
#include "fit/subsample/indexed_max_heap.h"
#include "fit/subsample/fixed_radius_neighbours.h"

namespace csrbf {
namespace {

using subsample_internal::IndexedMaxHeap;

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

Status CheckInput(std::span<const Vec3> points, std::span<const double> curvature,
                  const SubsampleOptions& o) {
  auto bad = [](const std::string& m) { return Status(ErrorCode::kInvalidArgument, "subsample: " + m); };
  if (points.size() != curvature.size()) {
    return bad(std::to_string(points.size()) + " points but " + std::to_string(curvature.size()) +
               " curvatures");
  }
  if (points.size() < 2 || points.size() >= IndexedMaxHeap::kAbsent) {
    return bad("need between 2 and 2^32 - 2 points, got " + std::to_string(points.size()));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(curvature[i]) || curvature[i] < 0) {
      return bad("non-finite point or negative/non-finite curvature at index " +
                 std::to_string(i));
    }
  }
  if (!(o.sigma >= 0) || !std::isfinite(o.sigma) || !(o.alpha >= 0) || !std::isfinite(o.alpha)) {
    return bad("alpha and sigma must be finite and >= 0");
  }

  if (!(o.epsilon_absolute >= 0) || !std::isfinite(o.epsilon_absolute) ||
      (o.epsilon_absolute == 0 && !(o.epsilon_relative > 0)) || !std::isfinite(o.epsilon_relative)) {
    return bad("epsilon_relative (or epsilon_absolute) must be finite and > 0");
  }
  if (!(o.target_ratio >= 0 && o.target_ratio <= 1)) return bad("target_ratio must be in [0, 1]");
  if (o.target_points != 0 && o.target_ratio != 0) {
    return bad("set at most one of target_points and target_ratio");
  }
  if (!o.min_density && o.target_points == 0 && o.target_ratio == 0) {
    return bad("min_density = false needs a target, or every point would go");
  }
  return Status::Ok();
}

}  // namespace

namespace {

// One greedy run of eq. 9 with result->sigma and result->epsilon already set.
void RunCore(std::span<const Vec3> points, std::span<const double> max_abs_curvature,
             uint64_t target, bool min_density, uint64_t max_list_bytes,
             SubsampleResult* result) {
  const uint32_t n = static_cast<uint32_t>(points.size());
  // Neighbours (self excluded): stored lists when they fit the budget (the
  // fast path), else enumerated from the grid at each use, so memory stays
  // O(n) at any alpha. The list size is estimated from a strided sample.
  const double sigma = result->sigma;
  const double inv_sigma = 1.0 / sigma;
  const subsample_internal::NeighbourGrid grid(points, sigma);
  uint64_t sampled = 0, sample_count = 0;
  for (uint32_t i = 0; i < n; i += std::max<uint32_t>(1, n / 1024)) {
    grid.ForEach(i, [&](uint32_t) { ++sampled; });
    ++sample_count;
  }
  const double list_bytes =
      4.0 * static_cast<double>(sampled) / static_cast<double>(sample_count) * n;
  const bool stored = list_bytes <= static_cast<double>(max_list_bytes);
  subsample_internal::NeighbourLists lists;
  if (stored) lists = subsample_internal::FindNeighbours(grid, n);
  auto for_each = [&](uint32_t i, auto&& f) {
    if (stored) {
      const uint32_t* nb = lists.indices.data() + lists.start[i];
      for (uint32_t e = 0; e < lists.count[i]; ++e) f(nb[e]);
    } else {
      grid.ForEach(i, f);
    }
  };
  std::vector<uint32_t> count(n);
  std::vector<double> sum(n);
  for (uint32_t i = 0; i < n; ++i) {
    double s = 1.0;  // phi(0): the point itself
    uint32_t c = 1;
    for_each(i, [&](uint32_t j) {
      const double r = std::sqrt(SquaredDistance(points[i], points[j])) * inv_sigma;
      s += KernelValue(Kernel::kC2, r);
      ++c;
    });
    sum[i] = s;
    count[i] = c;
  }
  {
    std::vector<double> counts(count.begin(), count.end());
    result->median_initial_count = static_cast<uint32_t>(Median(std::move(counts)));
  }
  std::vector<double> k(n);
  std::vector<double> keys(n);
  std::vector<bool> removable(n);
  for (uint32_t i = 0; i < n; ++i) {
    k[i] = result->epsilon + max_abs_curvature[i];
    keys[i] = static_cast<double>(count[i]) * sum[i] / k[i];
    removable[i] = !min_density || count[i] > 1;
  }
  IndexedMaxHeap heap(std::move(keys), removable);
  std::vector<uint8_t> alive(n, 1);  // bytes, not vector<bool>: the hot loop reads it
  uint64_t live = n;
  result->removal_order.reserve(target < n ? n - target : 0);
  result->removal_cost.reserve(target < n ? n - target : 0);
  result->stop_reason = SubsampleResult::StopReason::kTargetReached;
  while (live > target) {
    if (heap.empty()) {
      result->stop_reason = SubsampleResult::StopReason::kMinimalDensity;
      break;
    }
    const uint32_t m = heap.top();
    result->removal_order.push_back(m);
    result->removal_cost.push_back(heap.key(m));
    heap.Pop();
    alive[m] = 0;
    --live;
    for_each(m, [&](uint32_t j) {
      if (!alive[j]) return;
      // Same operands, same order as at initialization: the exact term leaves.
      const double r = std::sqrt(SquaredDistance(points[j], points[m])) * inv_sigma;
      sum[j] -= KernelValue(Kernel::kC2, r);
      --count[j];
      if (!heap.contains(j)) return;
      if (min_density && count[j] == 1) {
        heap.Erase(j);  // alone in its support: kept for good
      } else {
        heap.Decrease(j, static_cast<double>(count[j]) * sum[j] / k[j]);
      }
    });
  }
  result->kept.reserve(live);
  for (uint32_t i = 0; i < n; ++i) {
    if (alive[i]) result->kept.push_back(i);
  }
}

// Auto alpha (SubsampleOptions::alpha = 0): the minimal-density count falls
// about as 1 / alpha^2, and removing past it (isolated points) costs PSNR
// sharply, while a support much larger than needed smooths away detail. So
// alpha is chosen so that the minimal density lands just under the target:
// alpha = sqrt(M_1 / (0.9 T)), M_1 the minimal-density count at alpha = 1.
constexpr double kAutoAlphaMargin = 0.9;
constexpr double kAutoAlphaMin = 0.5, kAutoAlphaMax = 4.0;

}  // namespace

Result<SubsampleResult> Subsample(std::span<const Vec3> points,
                                  std::span<const double> max_abs_curvature,
                                  const SubsampleOptions& options) {
  CSRBF_RETURN_IF_ERROR(CheckInput(points, max_abs_curvature, options));
  const uint32_t n = static_cast<uint32_t>(points.size());
  uint64_t target = 0;
  if (options.target_points != 0) target = options.target_points;
  if (options.target_ratio != 0) {
    target = static_cast<uint64_t>(std::ceil(options.target_ratio * static_cast<double>(n)));
  }
  SubsampleResult result;
  double rec = 0;
  if (options.sigma > 0) {
    result.sigma = options.sigma;
  } else {
    CSRBF_ASSIGN_OR_RETURN(rec, RecommendedSupportSize(points));
  }
  if (options.epsilon_absolute > 0) {
    result.epsilon = options.epsilon_absolute;
  } else {
    // Relative to the model's own curvature scale, so that epsilon means the
    // same on every model and in every unit (issue "fit").
    const double median = Median({max_abs_curvature.begin(), max_abs_curvature.end()});
    result.epsilon = options.epsilon_relative * median;
    // A flat input (median 0): any positive constant gives the same order.
    if (!(result.epsilon > 0)) result.epsilon = 1.0;
  }
  if (options.sigma > 0) {
    result.alpha = rec > 0 ? options.sigma / rec : 0;
  } else if (options.alpha > 0) {
    result.alpha = options.alpha;
  } else {
    SubsampleResult probe;
    probe.sigma = rec;
    probe.epsilon = result.epsilon;
    if (target == 0 || target >= n) {
      result.alpha = 1.0;
    } else {
      RunCore(points, max_abs_curvature, /*target=*/0, /*min_density=*/true,
              options.max_neighbour_list_bytes, &probe);
      const double m1 = static_cast<double>(probe.kept.size());
      result.alpha = std::clamp(std::sqrt(m1 / (kAutoAlphaMargin * static_cast<double>(target))),
                                kAutoAlphaMin, kAutoAlphaMax);
    }
  }
  if (!(options.sigma > 0)) result.sigma = result.alpha * rec;
  RunCore(points, max_abs_curvature, target, options.min_density,
          options.max_neighbour_list_bytes, &result);
  return result;
}

}  // namespace csrbf
