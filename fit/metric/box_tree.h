// A bounding-box hierarchy for nearest-primitive queries (decoder side,
// module csrbf_metric; internal header). One implementation serves the
// triangles of a mesh and the points of a point set: the caller gives one box
// per primitive and, at query time, the exact squared distance to a
// primitive.
//
// Build: primitives are split at the median of their box centres along the
// longest axis of the centres' box, down to leaves of at most kLeafSize, so
// the depth is at most ceil(log2(n / kLeafSize)) + 1 (< 40 for any n that
// fits in uint32) and the build is O(n log n). Deterministic: the tree
// depends only on the boxes (std::nth_element on (centre, index) pairs with
// no ties).
//
// Query: depth first, nearer child first, a subtree skipped when its box is
// no nearer than the best distance so far. Exact as long as the callback's
// distance to a primitive is never below the distance to its box.
//
// Thread-safety: immutable after construction; queries may run concurrently.
// Memory: about 64 bytes per primitive.
#ifndef CSRBF_FIT_METRIC_BOX_TREE_H_
#define CSRBF_FIT_METRIC_BOX_TREE_H_

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::metric_internal {

// Squared distance from q to the box (0 inside).
inline double SquaredDistanceToBox(const Vec3& q, const Box& b) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double below = b.lo[a] - q[a], above = q[a] - b.hi[a];
    const double d = below > 0 ? below : (above > 0 ? above : 0.0);
    d2 += d * d;
  }
  return d2;
}

class BoxTree {
 public:
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  static constexpr uint32_t kLeafSize = 4;

  BoxTree() = default;
  // One box per primitive, lo <= hi, finite. At most 2^32 - 2 primitives.
  explicit BoxTree(std::span<const Box> boxes);

  bool empty() const { return nodes_.empty(); }

  // The primitive nearest to q: `squared_distance(index)` returns the exact
  // squared distance from q to primitive `index` (+infinity to exclude it).
  // Only primitives nearer than sqrt(*best2) are considered; on return *best2
  // holds the best squared distance found (unchanged when none is nearer)
  // and the result is its index, or kNone.
  template <typename SquaredDistance>
  uint32_t Nearest(const Vec3& q, SquaredDistance&& squared_distance, double* best2) const;

 private:
  // A leaf when count > 0: primitives order_[first .. first + count). An
  // inner node's children are nodes_[self + 1] and nodes_[first].
  struct Node {
    Box box;
    uint32_t first = 0;
    uint32_t count = 0;
  };
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;
};

template <typename SquaredDistance>
uint32_t BoxTree::Nearest(const Vec3& q, SquaredDistance&& squared_distance, double* best2) const {
  uint32_t best = kNone;
  if (nodes_.empty()) return best;
  struct Entry {
    uint32_t node;
    double d2;
  };
  Entry stack[96];  // depth < 40, and each level leaves at most one sibling
  int top = 0;
  stack[top++] = {0, SquaredDistanceToBox(q, nodes_[0].box)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (!(e.d2 < *best2)) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k) {
        const double d2 = squared_distance(order_[k]);
        if (d2 < *best2) {
          *best2 = d2;
          best = order_[k];
        }
      }
      continue;
    }
    const uint32_t left = e.node + 1, right = n.first;
    const double dl = SquaredDistanceToBox(q, nodes_[left].box);
    const double dr = SquaredDistanceToBox(q, nodes_[right].box);
    // Push the farther child first so the nearer one is searched first.
    if (dl <= dr) {
      stack[top++] = {right, dr};
      stack[top++] = {left, dl};
    } else {
      stack[top++] = {left, dl};
      stack[top++] = {right, dr};
    }
  }
  return best;
}

}  // namespace csrbf::metric_internal

#endif  // CSRBF_FIT_METRIC_BOX_TREE_H_
