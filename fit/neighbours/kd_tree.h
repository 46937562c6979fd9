// Internal, header-only: a 3-D kd-tree over a span of Vec3 (nanoflann), for
// the modules that declare csrbf_neighbours (fit/neighbours itself, fit/io,
// fit/curvature, fit/subsample, fit/solve) and the tests and benchmarks.
// Never include from a public header; the tools use point_queries.h.
//
// The tree references the caller's points: the span must outlive the tree and
// must not change. An empty point set is allowed (every query finds nothing);
// nanoflann itself would throw on it.
#ifndef CSRBF_FIT_NEIGHBOURS_KD_TREE_H_
#define CSRBF_FIT_NEIGHBOURS_KD_TREE_H_

#include <nanoflann.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf {

class KdTree {
 public:
  // `leaf_size` trades build time against query time. Queries find the same
  // points whatever it is (up to ties in distance), but Radius returns them in
  // an order that depends on it, so a caller whose output depends on that
  // order keeps its value.
  explicit KdTree(std::span<const Vec3> points, size_t leaf_size = 12) : adaptor_{points} {
    if (!points.empty()) {
      index_ = std::make_unique<Index>(3, adaptor_,
                                       nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
      index_->buildIndex();
    }
  }
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  size_t size() const { return adaptor_.points.size(); }

  // Up to k nearest points (the query point itself included if it is in the
  // set), nearest first; returns how many were found.
  size_t Knn(const Vec3& q, size_t k, uint32_t* indices, double* squared_distances) const {
    if (!index_ || k == 0) return 0;
    const double p[3] = {q.x, q.y, q.z};
    return index_->knnSearch(p, k, indices, squared_distances);
  }

  // All points with squared distance < radius2, unsorted.
  void Radius(const Vec3& q, double radius2,
              std::vector<std::pair<uint32_t, double>>* out) const {
    out->clear();
    if (!index_) return;
    const double p[3] = {q.x, q.y, q.z};
    nanoflann::SearchParams params(32, 0.0f, false);
    index_->radiusSearch(p, radius2, *out, params);
  }

  // Like Radius, but stops once more than `limit` points are found and
  // returns false then (`out` holds limit + 1 of them, an arbitrary choice).
  bool RadiusLimited(const Vec3& q, double radius2, size_t limit,
                     std::vector<std::pair<uint32_t, double>>* out) const {
    out->clear();
    if (!index_) return true;
    const double p[3] = {q.x, q.y, q.z};
    LimitedResultSet set{radius2, limit, out};
    index_->findNeighbors(set, p, nanoflann::SearchParams(32, 0.0f, false));
    return out->size() <= limit;
  }

 private:
  struct Adaptor {
    std::span<const Vec3> points;
    size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  // nanoflann's result-set protocol; addPoint returning false ends the search.
  struct LimitedResultSet {
    double radius2;
    size_t limit;
    std::vector<std::pair<uint32_t, double>>* out;
    size_t size() const { return out->size(); }
    bool full() const { return true; }
    double worstDist() const { return radius2; }
    bool addPoint(double dist, uint32_t index) {
      if (dist < radius2) out->emplace_back(index, dist);
      return out->size() <= limit;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                    Adaptor, 3, uint32_t>;
  Adaptor adaptor_;
  std::unique_ptr<Index> index_;
};

}  // namespace csrbf

#endif  // CSRBF_FIT_NEIGHBOURS_KD_TREE_H_
