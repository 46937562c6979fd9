// A nanoflann kd-tree over a span of Vec3, shared by the curvature and subsample modules'
// neighbour queries. Internal: nanoflann never appears in public headers.
#ifndef CSRBF_FIT_IO_POINT_INDEX_H_
#define CSRBF_FIT_IO_POINT_INDEX_H_

#include <nanoflann.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::fit_internal {

// nanoflann dataset adaptor. The span must outlive the index.
struct PointSpanAdaptor {
  std::span<const Vec3> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, PointSpanAdaptor>, PointSpanAdaptor, 3, uint32_t>;

class PointIndex {
 public:
  explicit PointIndex(std::span<const Vec3> points)
      : adaptor_{points}, tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree_.buildIndex();
  }
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // All points with |p - q| < radius, as (index, squared distance), unsorted.
  void Radius(const Vec3& q, double radius,
              std::vector<std::pair<uint32_t, double>>* out) const {
    const double qa[3] = {q.x, q.y, q.z};
    nanoflann::SearchParams params(32, 0.0f, false);
    tree_.radiusSearch(qa, radius * radius, *out, params);
  }
  // Like Radius, but stops once more than `limit` points are found; returns
  // false then (`out` holds limit + 1 of them, an arbitrary selection).
  bool RadiusLimited(const Vec3& q, double radius, size_t limit,
                     std::vector<std::pair<uint32_t, double>>* out) const {
    const double qa[3] = {q.x, q.y, q.z};
    out->clear();
    LimitedResultSet set{radius * radius, limit, out};
    tree_.findNeighbors(set, qa, nanoflann::SearchParams(32, 0.0f, false));
    return out->size() <= limit;
  }
  // The k nearest points (k <= size), ascending distance.
  size_t Knn(const Vec3& q, size_t k, uint32_t* idx, double* sq_dist) const {
    const double qa[3] = {q.x, q.y, q.z};
    return tree_.knnSearch(qa, k, idx, sq_dist);
  }

 private:
  // nanoflann result-set protocol; addPoint returning false ends the search.
  struct LimitedResultSet {
    double radius_sq;
    size_t limit;
    std::vector<std::pair<uint32_t, double>>* out;
    size_t size() const { return out->size(); }
    bool full() const { return true; }
    double worstDist() const { return radius_sq; }
    bool addPoint(double dist, uint32_t index) {
      if (dist < radius_sq) out->emplace_back(index, dist);
      return out->size() <= limit;
    }
  };

  PointSpanAdaptor adaptor_;
  KdTree tree_;
};

}  // namespace csrbf::fit_internal

#endif  // CSRBF_FIT_IO_POINT_INDEX_H_
