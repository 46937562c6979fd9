// spec §9.4.1: exact k nearest neighbours: the entry point, and the bucketed
// kd-tree used when the uniform grid (normal_grid.cc) does not fit the set.
#include "codec/geom/normal_neighbours.h"

#include <algorithm>
#include <limits>

#include "codec/geom/knn_best.h"

namespace csrbf::geom {
namespace {

constexpr uint32_t kBucket = 16;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A point in tree order, with its index: buckets are scanned contiguously.
struct Point {
  double c[3];
  uint32_t j;
};

struct Node {
  uint32_t lo = 0, hi = 0;        // range of Tree::pts_
  int32_t left = -1, right = -1;  // children; -1 for a bucket
  double box_lo[3] = {}, box_hi[3] = {};
};

// A lower bound of the rounded d between any point of box a and any point of
// box b: each rounded coordinate difference is at least the rounded gap
// (rounding is monotone), and so are the squares and their sums.
double BoxGap2(const double* alo, const double* ahi, const double* blo, const double* bhi) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    double g = 0;
    if (alo[a] > bhi[a]) {
      g = alo[a] - bhi[a];
    } else if (blo[a] > ahi[a]) {
      g = blo[a] - ahi[a];
    }
    d = d + g * g;
  }
  return d;
}

using Best = KnnBest;

class Tree {
 public:
  explicit Tree(std::span<const Vec3> p) : pts_(p.size()) {
    for (uint32_t i = 0; i < pts_.size(); ++i) pts_[i] = {{p[i].x, p[i].y, p[i].z}, i};
    nodes_.reserve(4 * (p.size() / kBucket + 1));
    Build(0, static_cast<uint32_t>(p.size()));
  }

  // Fills out (k entries per point). Bucket by bucket: the queries of a
  // bucket share one list of candidate buckets, found with the largest k-th
  // distance its queries see inside their own bucket; each query then skips
  // the candidates whose box is farther than its current k-th best.
  void AllQueries(int k, uint32_t* out) const {
    std::vector<int32_t> cand;
    for (const int32_t b : buckets_) {
      const Node& own = nodes_[b];
      // With more than k points in the bucket, every query's k-th best is
      // within the bucket's box; the rounded squared diagonal bounds it.
      double radius = kInf;
      if (own.hi - own.lo > static_cast<uint32_t>(k)) {
        radius = 0;
        for (int a = 0; a < 3; ++a) {
          const double e = own.box_hi[a] - own.box_lo[a];
          radius = radius + e * e;
        }
      }
      cand.clear();
      Collect(0, own, radius, &cand);
      for (uint32_t r = own.lo; r < own.hi; ++r) {
        const Point& q = pts_[r];
        Best best(k, q.j);
        Scan(q, own, &best);
        for (const int32_t c : cand) {
          if (c == b) continue;
          const Node& n = nodes_[c];
          if (BoxGap2(q.c, q.c, n.box_lo, n.box_hi) > best.Worst()) continue;
          Scan(q, n, &best);
        }
        best.Write(out + size_t{q.j} * k);
      }
    }
  }

  // One query (the grid search's fallback): the nearer child first, a
  // subtree skipped only when its box is strictly farther than the k-th best.
  void Query(const Vec3& p, uint32_t self, int k, uint32_t* row) const {
    const Point q{{p.x, p.y, p.z}, self};
    Best best(k, self);
    Search(0, q, &best);
    best.Write(row);
  }

 private:
  void Search(int32_t node, const Point& q, Best* best) const {
    const Node& n = nodes_[node];
    if (BoxGap2(q.c, q.c, n.box_lo, n.box_hi) > best->Worst()) return;
    if (n.left < 0) {
      Scan(q, n, best);
      return;
    }
    const Node& l = nodes_[n.left];
    const Node& r = nodes_[n.right];
    if (BoxGap2(q.c, q.c, l.box_lo, l.box_hi) <= BoxGap2(q.c, q.c, r.box_lo, r.box_hi)) {
      Search(n.left, q, best);
      Search(n.right, q, best);
    } else {
      Search(n.right, q, best);
      Search(n.left, q, best);
    }
  }

  void Scan(const Point& q, const Node& n, Best* best) const {
    for (uint32_t r = n.lo; r < n.hi; ++r) {
      const Point& p = pts_[r];
      const double dx = q.c[0] - p.c[0], dy = q.c[1] - p.c[1], dz = q.c[2] - p.c[2];
      const double d = (dx * dx + dy * dy) + dz * dz;
      if (d > best->Worst()) continue;  // the common case
      best->Consider(p.j, d);
    }
  }

  // Buckets under `node` whose box may hold a point within squared distance
  // `radius` of a point of `own`'s box; ties are kept (<=).
  void Collect(int32_t node, const Node& own, double radius, std::vector<int32_t>* out) const {
    const Node& n = nodes_[node];
    if (BoxGap2(own.box_lo, own.box_hi, n.box_lo, n.box_hi) > radius) return;
    if (n.left < 0) {
      out->push_back(node);
      return;
    }
    Collect(n.left, own, radius, out);
    Collect(n.right, own, radius, out);
  }

  int32_t Build(uint32_t lo, uint32_t hi) {
    const int32_t id = static_cast<int32_t>(nodes_.size());
    nodes_.emplace_back();
    Node box;
    for (int a = 0; a < 3; ++a) box.box_lo[a] = box.box_hi[a] = pts_[lo].c[a];
    for (uint32_t r = lo; r < hi; ++r) {
      for (int a = 0; a < 3; ++a) {
        box.box_lo[a] = std::min(box.box_lo[a], pts_[r].c[a]);
        box.box_hi[a] = std::max(box.box_hi[a], pts_[r].c[a]);
      }
    }
    box.lo = lo;
    box.hi = hi;
    if (hi - lo <= kBucket) {
      nodes_[id] = box;
      buckets_.push_back(id);
      return id;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (box.box_hi[a] - box.box_lo[a] > box.box_hi[axis] - box.box_lo[axis]) axis = a;
    const uint32_t mid = lo + (hi - lo) / 2;
    std::nth_element(pts_.begin() + lo, pts_.begin() + mid, pts_.begin() + hi,
                     [axis](const Point& a, const Point& b) {
                       return a.c[axis] < b.c[axis] || (a.c[axis] == b.c[axis] && a.j < b.j);
                     });
    box.left = Build(lo, mid);
    box.right = Build(mid, hi);
    nodes_[id] = box;
    return id;
  }

  std::vector<Point> pts_;
  std::vector<int32_t> buckets_;
  std::vector<Node> nodes_;
};

}  // namespace

std::vector<uint32_t> NearestNeighboursKdTree(std::span<const Vec3> positions, int k) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  const Tree tree(positions);
  tree.AllQueries(k, out.data());
  return out;
}

std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  std::vector<uint32_t> unresolved;
  if (!GridNeighbours(positions, k, out.data(), &unresolved)) {
    const Tree tree(positions);
    tree.AllQueries(k, out.data());
    return out;
  }
  if (!unresolved.empty()) {
    const Tree tree(positions);
    for (const uint32_t i : unresolved) tree.Query(positions[i], i, k, out.data() + size_t{i} * k);
  }
  return out;
}

}  // namespace csrbf::geom
