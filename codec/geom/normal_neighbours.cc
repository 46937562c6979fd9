// spec §9.4.1: exact k nearest neighbours: the entry point, and the bucketed
// kd-tree used when the uniform grid (normal_grid.cc) does not fit the set.
//
// The tree is built over the distinct positions ("sites"), each with the
// ascending indices of the points there, and answers "the k + 1 best points
// of the whole set from this site" once per site; the row of each point at
// the site is that list without the point itself (removing one entry from
// an order keeps the order of the rest). So n coincident points cost one
// query and n rows, not n queries that each see n - 1 ties.
#include "codec/geom/normal_neighbours.h"

#include <algorithm>
#include <limits>

#include "codec/geom/knn_best.h"
#include "format/position_order.h"

namespace csrbf::geom {
namespace {

constexpr uint32_t kBucket = 16;
// A bucket whose shared candidate list would hold more buckets than this
// (its points have ties or no near neighbours) answers each query best-first.
constexpr size_t kMaxCandidateBuckets = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A distinct position and its points: members_[first .. first + count),
// ascending.
struct Site {
  double c[3];
  uint32_t first, count;
};

struct Node {
  uint32_t lo = 0, hi = 0;        // range of Tree::sites_
  int32_t left = -1, right = -1;  // children; -1 for a bucket
  uint32_t min_j = 0;             // the smallest point index under the node
  uint32_t points = 0;            // points (not sites) under the node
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

// True when no point under a node whose d is at least `gap` and whose index
// is at least `min_j` can enter `best`: (d, j) >= (gap, min_j) is not below
// the k-th best (d, j). The index half is what bounds ties: once the k best
// are at distance d*, a subtree at gap d* is skipped unless it holds a
// smaller index.
bool Prunable(double gap, uint32_t min_j, const KnnBest& best) {
  return gap > best.Worst() || (gap == best.Worst() && min_j > best.WorstIndex());
}

class Tree {
 public:
  // `order` lists the point indices sorted by position, equal positions
  // adjacent and each run ascending.
  Tree(std::span<const Vec3> p, const std::vector<uint32_t>& order, uint64_t* work)
      : members_(order), work_(work) {
    for (uint32_t r = 0; r < order.size();) {
      const Vec3& a = p[order[r]];
      uint32_t e = r + 1;
      while (e < order.size() && p[order[e]] == a) ++e;
      sites_.push_back({{a.x, a.y, a.z}, r, e - r});
      r = e;
    }
    nodes_.reserve(4 * (sites_.size() / kBucket + 1));
    Build(0, static_cast<uint32_t>(sites_.size()));
  }

  size_t sites() const { return sites_.size(); }

  // Fills out (k entries per point). Bucket by bucket: the queries of a
  // bucket share one list of candidate buckets, found with the largest
  // (k+1)-th distance its queries see inside their own bucket; each query
  // then skips the candidates that cannot improve its current best. A
  // bucket whose list grows past kMaxCandidateBuckets queries best-first.
  void AllQueries(int k, uint32_t* out) {
    std::vector<int32_t> cand;
    for (const int32_t b : buckets_) {
      const Node& own = nodes_[b];
      // With more than k points in the bucket, every query's (k+1)-th best
      // (itself included) is within the bucket's box; the rounded squared
      // diagonal bounds it.
      double radius = kInf;
      if (own.points > static_cast<uint32_t>(k)) {
        radius = 0;
        for (int a = 0; a < 3; ++a) {
          const double e = own.box_hi[a] - own.box_lo[a];
          radius = radius + e * e;
        }
      }
      cand.clear();
      const bool listed = Collect(0, own, radius, &cand);
      for (uint32_t r = own.lo; r < own.hi; ++r) {
        const Site& q = sites_[r];
        KnnBest best(k + 1, kNoNeighbour);
        if (listed) {
          Scan(q.c, own, &best);
          for (const int32_t c : cand) {
            if (c == b) continue;
            const Node& n = nodes_[c];
            Count(1);
            if (Prunable(BoxGap2(q.c, q.c, n.box_lo, n.box_hi), n.min_j, best)) continue;
            Scan(q.c, n, &best);
          }
        } else {
          BestFirst(q.c, &best);
        }
        WriteRows(q, best, k, out);
      }
    }
  }

  // The row of point `self` at p (the grid search's fallback).
  void Query(const Vec3& p, uint32_t self, int k, uint32_t* row) {
    const double c[3] = {p.x, p.y, p.z};
    KnnBest best(k + 1, kNoNeighbour);
    BestFirst(c, &best);
    WriteRow(best, self, k, row);
  }

 private:
  void Count(uint64_t n) {
    if (work_) *work_ += n;
  }

  // Nodes in ascending (gap, min_j), a node's key bounding every (d, j)
  // under it, so the first prunable node ends the search. Every node it
  // visits has gap below the final k-th best d, or gap equal to it and an
  // index no larger than the final k-th best index: ties cost the paths to
  // the k winners' buckets, not the whole tied set.
  void BestFirst(const double* q, KnnBest* best) {
    heap_.clear();
    auto later = [](const Entry& a, const Entry& b) {
      return a.gap > b.gap || (a.gap == b.gap && a.min_j > b.min_j);
    };
    auto push = [&](int32_t id) {
      const Node& n = nodes_[id];
      heap_.push_back({BoxGap2(q, q, n.box_lo, n.box_hi), n.min_j, id});
      std::push_heap(heap_.begin(), heap_.end(), later);
    };
    push(0);
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Entry e = heap_.back();
      heap_.pop_back();
      Count(1);
      if (Prunable(e.gap, e.min_j, *best)) break;
      const Node& n = nodes_[e.node];
      if (n.left < 0) {
        Scan(q, n, best);
      } else {
        push(n.left);
        push(n.right);
      }
    }
  }

  // The points of a bucket, site by site. A site's points share d and are
  // in ascending index, so the first one rejected rejects the rest.
  void Scan(const double* q, const Node& n, KnnBest* best) {
    Count(n.hi - n.lo);
    for (uint32_t r = n.lo; r < n.hi; ++r) {
      const Site& p = sites_[r];
      const double dx = q[0] - p.c[0], dy = q[1] - p.c[1], dz = q[2] - p.c[2];
      const double d = (dx * dx + dy * dy) + dz * dz;
      if (d > best->Worst()) continue;  // the common case
      for (uint32_t m = p.first; m < p.first + p.count; ++m)
        if (!best->Consider(members_[m], d)) break;
    }
  }

  // The k best without `self` from the k + 1 best of the whole set.
  static void WriteRow(const KnnBest& best, uint32_t self, int k, uint32_t* row) {
    uint32_t all[KnnBest::kMaxK];
    best.Write(all);
    int w = 0;
    for (int r = 0; r <= k && w < k; ++r)
      if (all[r] != self) row[w++] = all[r];
    for (; w < k; ++w) row[w] = kNoNeighbour;
  }

  void WriteRows(const Site& q, const KnnBest& best, int k, uint32_t* out) {
    Count(uint64_t{q.count} * uint64_t(k + 1));
    for (uint32_t m = q.first; m < q.first + q.count; ++m)
      WriteRow(best, members_[m], k, out + size_t{members_[m]} * k);
  }

  // Buckets under `node` whose box may hold a point within squared distance
  // `radius` of a point of `own`'s box; ties are kept (<=). False when more
  // than kMaxCandidateBuckets are found (the list is then incomplete).
  bool Collect(int32_t node, const Node& own, double radius, std::vector<int32_t>* out) {
    const Node& n = nodes_[node];
    Count(1);
    if (BoxGap2(own.box_lo, own.box_hi, n.box_lo, n.box_hi) > radius) return true;
    if (n.left < 0) {
      out->push_back(node);
      return out->size() <= kMaxCandidateBuckets;
    }
    return Collect(n.left, own, radius, out) && Collect(n.right, own, radius, out);
  }

  int32_t Build(uint32_t lo, uint32_t hi) {
    const int32_t id = static_cast<int32_t>(nodes_.size());
    nodes_.emplace_back();
    Node box;
    for (int a = 0; a < 3; ++a) box.box_lo[a] = box.box_hi[a] = sites_[lo].c[a];
    box.min_j = std::numeric_limits<uint32_t>::max();
    for (uint32_t r = lo; r < hi; ++r) {
      for (int a = 0; a < 3; ++a) {
        box.box_lo[a] = std::min(box.box_lo[a], sites_[r].c[a]);
        box.box_hi[a] = std::max(box.box_hi[a], sites_[r].c[a]);
      }
      box.min_j = std::min(box.min_j, members_[sites_[r].first]);
      box.points += sites_[r].count;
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
    // Sites are distinct, so this order is strict up to the other axes; the
    // first member breaks the remaining ties (any order would be exact).
    std::nth_element(sites_.begin() + lo, sites_.begin() + mid, sites_.begin() + hi,
                     [this, axis](const Site& a, const Site& b) {
                       return a.c[axis] < b.c[axis] ||
                              (a.c[axis] == b.c[axis] && members_[a.first] < members_[b.first]);
                     });
    box.left = Build(lo, mid);
    box.right = Build(mid, hi);
    nodes_[id] = box;
    return id;
  }

  struct Entry {
    double gap;
    uint32_t min_j;
    int32_t node;
  };

  std::vector<uint32_t> members_;
  std::vector<Site> sites_;
  std::vector<int32_t> buckets_;
  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  uint64_t* work_;
};

}  // namespace

std::vector<uint32_t> NearestNeighboursKdTree(std::span<const Vec3> positions, int k,
                                              uint64_t* work) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  Tree tree(positions, PositionOrder(positions), work);
  tree.AllQueries(k, out.data());
  return out;
}

std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k, uint64_t* work) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  const std::vector<uint32_t> order = PositionOrder(positions);
  bool distinct = true;
  for (size_t r = 1; r < order.size() && distinct; ++r)
    distinct = !(positions[order[r]] == positions[order[r - 1]]);
  // Coincident positions go to the tree, which groups them; the grid would
  // see each as a cell full of ties.
  std::vector<uint32_t> unresolved;
  if (!distinct || !GridNeighbours(positions, k, out.data(), &unresolved, work)) {
    Tree tree(positions, order, work);
    tree.AllQueries(k, out.data());
    return out;
  }
  if (!unresolved.empty()) {
    Tree tree(positions, order, work);
    for (const uint32_t i : unresolved) tree.Query(positions[i], i, k, out.data() + size_t{i} * k);
  }
  return out;
}

}  // namespace csrbf::geom
