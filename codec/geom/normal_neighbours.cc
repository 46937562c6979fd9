// spec §9.4.1: exact k nearest neighbours: the entry point, and the nested
// grids that answer what the single grid (normal_grid.cc) does not.
//
// The nested grids are built over the distinct positions ("sites"), each
// with the ascending indices of the points there, and numbered by their
// smallest index. A box of sites gets a CellGrid: the single grid's cells
// (2 per site, at most half its longest extent) where they are at least
// kFineCellMin wide, else at most 5 cells per axis; a cell holding more than
// kMaxGridCellPoints sites becomes a box of its own over its sites' bounding
// box, so a cell that a search scans never holds many sites, however
// clustered the set, and a nested box has at most half its parent's extent.
//
// One search per site finds the k + 1 best points of the whole set, and each
// point there takes that list without itself (removing one entry from an
// order keeps the order of the rest): n coincident points cost one search
// and n rows. A search visits a grid in rings of cells around the query's
// cell; it skips a cell or nested box whose (rounded squared gap, smallest
// index) is above the current k+1-th best (d, j), descends into the nested
// boxes it does not skip, and stops once every site beyond the ring is
// farther than that best. The gap beyond a ring is measured to the sites
// themselves: per axis and side, the extreme coordinate of the sites beyond,
// so no rounding margin is needed. Rounding is monotone, so a rounded
// coordinate difference is at least the rounded gap, and so are the squares
// and their sums: pruning never drops a candidate. The smallest index is
// what bounds ties, as in a tree: once the k + 1 best are at d*, a cell or
// box at gap d* is skipped unless it holds a smaller index, so a tie costs
// the paths to the winners.
//
// Ties. In a box narrower than kTiedExtent on every axis, every coordinate
// difference squares to 0, so its points are at d = 0 from one another (the
// ties of squares that underflow); a query that sees the whole box at one d
// (0 from inside it) takes its points in ascending index until one is not
// among its best. At the other end, a ring beyond which every square
// overflows (d = +inf, the k+1-th best too) ends the search with the box's
// sites in ascending index.
//
// Depth: a nested box has at most half its parent's extent, so positions
// within 2^64 nest at most about 1,140 levels (a few for scanned shapes);
// the search recurses once per level.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include "codec/geom/knn_best.h"
#include "codec/geom/normal_neighbours.h"
#include "format/cell_grid.h"
#include "format/iterator_at.h"
#include "format/position_order.h"

namespace csrbf::geom {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// 2^-539 squared is 2^-1078, below half the smallest subnormal (2^-1075),
// so it rounds to 0.
constexpr double kTiedExtent = 0x1p-539;
// Near the underflow, a box's cell edge as a fraction of its longest extent:
// at most 5 cells per axis, so a search meets few cells per box and skips
// whole boxes by their (gap, smallest index), as a tree would, where every
// gap squares to 0.
constexpr double kBoxCellOfExtent = 0.25;
constexpr uint64_t kBoxCells = 5 * 5 * 5;
// A box whose fine cells (2 per site, as the single grid's) would be at least
// this wide uses them: their squares are normal, so rings beyond the first
// have a positive gap and an underflow tie cannot span many cells.
constexpr double kFineCellMin = 0x1p-500;

struct Site {
  Vec3 p;
  uint32_t first, count;  // its points: members_[first .. first + count), ascending
};

// One box of the nesting: a grid over its sites and, when tied, its points.
struct Box {
  std::optional<CellGrid> grid;  // none for a box of one site
  double scale = 1;              // the grid indexes scale * position (0.5 when a span overflows)
  // The site at each rank (ascending without a grid) and, for a rank in a
  // crowded cell, that cell's box (else -1).
  std::vector<uint32_t> site;
  std::vector<int32_t> child;
  std::vector<uint32_t> cell_end;   // the rank after the cell of each rank
  std::vector<uint32_t> ascending;  // its sites in ascending index
  // low[a][b]: the smallest coordinate on axis a of a site whose cell
  // coordinate is at least b (+inf if none); high[a][b]: the largest of one
  // whose coordinate is at most b (-inf if none).
  std::vector<double> low[3], high[3];
  std::vector<uint32_t> tied;  // tied: its points, ascending
  double lo[3] = {}, hi[3] = {};
  uint32_t min_j = 0;  // the smallest point index in the box
  uint32_t end = 0;    // the rank after its cell in the parent's grid
};

// A lower bound of the rounded d from q to any point whose coordinates on
// each axis a differ from q's by at least g[a] (spec order of the sum).
double SquaredSum(const double* g) { return (g[0] * g[0] + g[1] * g[1]) + g[2] * g[2]; }

double BoxGap2(const double* q, const Box& b) {
  double g[3];
  for (int a = 0; a < 3; ++a) g[a] = q[a] < b.lo[a] ? b.lo[a] - q[a] : q[a] > b.hi[a] ? q[a] - b.hi[a] : 0.0;
  return SquaredSum(g);
}

// True when no point whose d is at least `gap` and whose index is at least
// `min_j` can enter `best`: (d, j) >= (gap, min_j) is not below the k-th
// best (d, j). The index half is what bounds ties: once the k best are at
// distance d*, a box at gap d* is skipped unless it holds a smaller index.
bool Prunable(double gap, uint32_t min_j, const KnnBest& best) {
  return gap > best.Worst() || (gap == best.Worst() && min_j > best.WorstIndex());
}

class NestedGrids {
 public:
  // `fine`: the single grid's cells where they are wide enough (for a search
  // from every site); else 5 per axis throughout (a cheaper build, for the
  // few queries the single grid leaves).
  NestedGrids(std::span<const Vec3> p, std::vector<uint32_t> order, bool fine, uint64_t* work)
      : members_(std::move(order)), fine_(fine), work_(work) {
    for (uint32_t r = 0; r < members_.size();) {
      const Vec3& a = p[members_[r]];
      uint32_t e = r + 1;
      while (e < members_.size() && p[members_[e]] == a) ++e;
      sites_.push_back({a, r, e - r});
      r = e;
    }
    std::sort(sites_.begin(), sites_.end(),
              [this](const Site& a, const Site& b) { return members_[a.first] < members_[b.first]; });
    site_of_.resize(members_.size());
    for (uint32_t s = 0; s < sites_.size(); ++s) {
      for (uint32_t m = sites_[s].first; m < sites_[s].first + sites_[s].count; ++m)
        site_of_[members_[m]] = s;
    }
    std::vector<uint32_t> all(sites_.size());
    std::iota(all.begin(), all.end(), 0u);
    boxes_.push_back(MakeBox(std::move(all)));
    for (size_t b = 0; b < boxes_.size(); ++b) Divide(b);  // appends the nested boxes
  }

  // Every row (k entries per point).
  void AllRows(int k, uint32_t* out) {
    for (const Site& s : sites_) {
      const KnnBest best = Best(s.p, k);
      Count(uint64_t{s.count} * uint64_t(k + 1));
      for (uint32_t m = s.first; m < s.first + s.count; ++m)
        WriteRow(best, members_[m], k, RowOf(out, members_[m], k));
    }
  }

  // The row of point i.
  void Row(uint32_t i, int k, uint32_t* row) { WriteRow(Best(sites_[site_of_[i]].p, k), i, k, row); }

 private:
  void Count(uint64_t n) {
    if (work_) *work_ += n;
  }

  Box MakeBox(std::vector<uint32_t> ids) {
    Box b;
    const Vec3& first = sites_[ids[0]].p;
    for (int a = 0; a < 3; ++a) b.lo[a] = b.hi[a] = first[a];
    for (const uint32_t s : ids) {
      for (int a = 0; a < 3; ++a) {
        b.lo[a] = std::min(b.lo[a], sites_[s].p[a]);
        b.hi[a] = std::max(b.hi[a], sites_[s].p[a]);
      }
    }
    b.min_j = members_[sites_[ids[0]].first];  // ids ascend, and so do their smallest indices
    bool tied = true;
    for (int a = 0; a < 3; ++a) tied = tied && b.hi[a] - b.lo[a] < kTiedExtent;
    if (tied) {
      for (const uint32_t s : ids) {
        b.tied.insert(b.tied.end(), IteratorAt(members_, sites_[s].first),
                      IteratorAt(members_, sites_[s].first + sites_[s].count));
      }
      std::sort(b.tied.begin(), b.tied.end());
    }
    b.site = std::move(ids);
    return b;
  }

  // Builds box b's grid and appends a box for each crowded cell.
  void Divide(size_t b) {
    std::vector<Box> nested;
    {
      Box& x = boxes_[b];
      double e[3], emax = 0;
      for (int a = 0; a < 3; ++a) x.scale = std::isfinite(x.hi[a] - x.lo[a]) ? x.scale : 0.5;
      for (int a = 0; a < 3; ++a) {
        e[a] = x.scale * x.hi[a] - x.scale * x.lo[a];
        emax = std::max(emax, e[a]);
      }
      // A quarter of the longest extent (at least the smallest subnormal, so
      // at most all of it): the extreme sites on that axis fall in different
      // cells, so every crowded cell holds fewer sites than x.
      const size_t m = x.site.size();
      if (!(emax > 0)) return;  // one site: tied
      double h = std::max(kBoxCellOfExtent * emax, std::numeric_limits<double>::denorm_min());
      uint64_t dense = kBoxCells;
      // Far above the underflow, where a ring's gap is positive, the single
      // grid's finer cells (at most half the extent) are faster.
      const double fine = fine_ ? std::min(NeighbourGridCell(e, m), 0.5 * emax) : 0.0;
      if (fine >= kFineCellMin) {
        h = fine;
        dense = NeighbourGridDenseCells(m);
      }
      std::vector<Vec3> scaled(m);
      for (size_t i = 0; i < m; ++i) scaled[i] = x.scale * sites_[x.site[i]].p;
      x.grid.emplace(scaled, h, dense);
      const CellGrid& g = *x.grid;
      std::vector<uint32_t> by_rank(m);
      for (size_t q = 0; q < m; ++q) by_rank[q] = x.site[g.order()[q]];
      x.ascending = std::exchange(x.site, std::move(by_rank));
      for (int a = 0; a < 3; ++a) {
        const size_t dims = size_t(g.dims(a));
        x.low[a].assign(dims, kInf);
        x.high[a].assign(dims, -kInf);
        for (const uint32_t s : x.site) {
          const double v = sites_[s].p[a];
          const size_t c = size_t(g.Coord(x.scale * v, a));
          x.low[a][c] = std::min(x.low[a][c], v);
          x.high[a][c] = std::max(x.high[a][c], v);
        }
        for (size_t c = dims - 1; c > 0; --c) x.low[a][c - 1] = std::min(x.low[a][c - 1], x.low[a][c]);
        for (size_t c = 1; c < dims; ++c) x.high[a][c] = std::max(x.high[a][c], x.high[a][c - 1]);
      }
      x.child.assign(m, -1);
      x.cell_end.resize(m);
      g.ForEachCell([&](const int64_t*, uint32_t first, uint32_t last) {
        std::fill(IteratorAt(x.cell_end, first), IteratorAt(x.cell_end, last), last);
        if (last - first <= kMaxGridCellPoints) return;
        // Ranks within a cell ascend by site, so the nested ids ascend too.
        nested.push_back(MakeBox({IteratorAt(x.site, first), IteratorAt(x.site, last)}));
        nested.back().end = last;
        std::fill(IteratorAt(x.child, first), IteratorAt(x.child, last),
                  int32_t(boxes_.size() + nested.size() - 1));
      });
      Count(m);
    }
    for (Box& n : nested) boxes_.push_back(std::move(n));
  }

  KnnBest Best(const Vec3& p, int k) {
    KnnBest best(k + 1, kNoNeighbour);
    const double q[3] = {p.x, p.y, p.z};
    Visit(boxes_[0], q, &best);
    return best;
  }

  void Visit(const Box& x, const double* q, KnnBest* best) {
    Count(1);
    if (!x.tied.empty() && TakeTied(x, q, best)) return;
    if (!x.grid) {  // one site (TakeTied takes it)
      for (const uint32_t s : x.site) Scan(s, q, best);
      return;
    }
    const CellGrid& g = *x.grid;
    const int64_t c[3] = {g.Coord(x.scale * q[0], 0), g.Coord(x.scale * q[1], 1),
                          g.Coord(x.scale * q[2], 2)};
    for (int64_t r = 0;; ++r) {
      double key = 0;  // a lower bound of d over ring r
      if (r > 0) {
        key = kInf;
        if (!BeyondRing(x, q, c, r - 1, &key) || key > best->Worst()) return;
        if (key == kInf) return ScanTiedAtInfinity(x, q, c, r - 1, best);
      }
      g.ForEachRingRow(c, r, [&](uint32_t first, uint32_t last, uint64_t) {
        Count(1);
        for (uint32_t s = first; s < last;) {
          const int32_t n = x.child[s];
          if (n >= 0) {
            const Box& y = boxes_[size_t(n)];
            if (!Prunable(BoxGap2(q, y), y.min_j, *best)) Visit(y, q, best);
            s = y.end;
            continue;
          }
          // A cell's first site holds its smallest index.
          const uint32_t end = x.cell_end[s];
          Count(1);
          if (Prunable(key, members_[sites_[x.site[s]].first], *best)) {
            s = end;
            continue;
          }
          for (; s < end; ++s) Scan(x.site[s], q, best);
        }
      });
    }
  }

  // False when no site of x lies beyond the cells within Chebyshev distance
  // r of cell c; otherwise *key is a lower bound of the d of each of them.
  static bool BeyondRing(const Box& x, const double* q, const int64_t* c, int64_t r, double* key) {
    double box[3];  // the gap from q to x's box on each axis
    for (int a = 0; a < 3; ++a) box[a] = q[a] < x.lo[a] ? x.lo[a] - q[a] : q[a] > x.hi[a] ? q[a] - x.hi[a] : 0.0;
    bool any = false;
    auto side = [&](int a, double gap) {
      double g[3] = {box[0], box[1], box[2]};
      g[a] = std::max(g[a], gap);
      *key = std::min(*key, SquaredSum(g));
      any = true;
    };
    for (int a = 0; a < 3; ++a) {
      const int64_t below = c[a] - r - 1, above = c[a] + r + 1;
      if (below >= 0 && x.high[a][size_t(below)] > -kInf) side(a, q[a] - x.high[a][size_t(below)]);
      if (above < x.grid->dims(a) && x.low[a][size_t(above)] < kInf) side(a, x.low[a][size_t(above)] - q[a]);
    }
    return any;
  }

  // Every site beyond ring r is at d = +inf, and so is the k+1-th best (the
  // squares overflow): only a smaller index can enter, so the sites are
  // taken in ascending index until one is above the k+1-th best's. Those in
  // the rings were scanned already (or their box pruned: all its indices are
  // above the k+1-th best's).
  void ScanTiedAtInfinity(const Box& x, const double* q, const int64_t* c, int64_t r,
                          KnnBest* best) {
    for (const uint32_t s : x.ascending) {
      if (members_[sites_[s].first] > best->WorstIndex()) return;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        const int64_t t = x.grid->Coord(x.scale * sites_[s].p[a], a);
        inside = inside && t >= c[a] - r && t <= c[a] + r;
      }
      if (!inside) {
        Scan(s, q, best);
      } else {
        Count(1);
      }
    }
  }

  // When the nearest and farthest corners of a tied box give one rounded d
  // (always from inside it, where both are 0, and from farther than about
  // 2^-487), every point in it is at that d: they enter in ascending index
  // until one does not (true). Otherwise (false) its grid is searched.
  bool TakeTied(const Box& x, const double* q, KnnBest* best) {
    double far[3];
    for (int a = 0; a < 3; ++a) far[a] = std::max(q[a] - x.lo[a], x.hi[a] - q[a]);
    const double d = SquaredSum(far);
    if (d != BoxGap2(q, x)) return false;
    for (const uint32_t j : x.tied) {
      Count(1);
      if (!best->Consider(j, d)) break;
    }
    return true;
  }

  // A site's points share d and ascend, so the first one rejected rejects
  // the rest.
  void Scan(uint32_t id, const double* q, KnnBest* best) {
    Count(1);
    const Site& p = sites_[id];
    const double dx = q[0] - p.p.x, dy = q[1] - p.p.y, dz = q[2] - p.p.z;
    const double d = (dx * dx + dy * dy) + dz * dz;
    if (d > best->Worst()) return;
    for (uint32_t m = p.first; m < p.first + p.count; ++m)
      if (!best->Consider(members_[m], d)) return;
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

  std::vector<uint32_t> members_;  // point indices, grouped by site
  std::vector<Site> sites_;
  std::vector<uint32_t> site_of_;  // the site of each point
  std::vector<Box> boxes_;         // boxes_[0] holds every site
  bool fine_;
  uint64_t* work_;
};

}  // namespace

std::vector<uint32_t> NearestNeighboursNested(std::span<const Vec3> positions, int k,
                                              uint64_t* work) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  NestedGrids grids(positions, PositionOrder(positions), true, work);
  grids.AllRows(k, out.data());
  return out;
}

std::vector<uint32_t> NearestNeighbours(std::span<const Vec3> positions, int k, uint64_t* work) {
  std::vector<uint32_t> out(positions.size() * static_cast<size_t>(k), kNoNeighbour);
  if (positions.size() < 2) return out;
  std::vector<uint32_t> order = PositionOrder(positions);
  bool distinct = true;
  for (size_t r = 1; r < order.size() && distinct; ++r)
    distinct = !(positions[order[r]] == positions[order[r - 1]]);
  // Coincident positions go to the nested grids, which group them; the
  // single grid would see each as a cell full of ties.
  std::vector<uint32_t> unresolved;
  if (!distinct || !GridNeighbours(positions, k, out.data(), &unresolved, work)) {
    NestedGrids grids(positions, std::move(order), true, work);
    grids.AllRows(k, out.data());
    return out;
  }
  if (!unresolved.empty()) {
    NestedGrids grids(positions, std::move(order), false, work);
    for (const uint32_t i : unresolved) grids.Row(i, k, RowOf(out.data(), i, k));
  }
  return out;
}

}  // namespace csrbf::geom
