// spec §9.4.1: exact k nearest neighbours through a uniform grid (the fast
// path of NearestNeighbours; normal_neighbours.h states the rule and why the
// answer is exact).
//
// Measured on the bunny voxel subsample of 9,871 points, k = 8 (codec_bench
// BM_NeighbourRows, CPU time, loaded machine): 3.7-4.6 ms against 10-12.7 ms
// for the kd-tree. Every query stops after the 3x3x3 block around its cell
// there (about 55 candidates; the fullest cell holds 12 points); the block is
// gathered once per cell for all its queries.
#include <algorithm>
#include <cmath>
#include <limits>

#include "codec/geom/knn_best.h"
#include "codec/geom/normal_neighbours.h"
#include "format/cell_grid.h"

namespace csrbf::geom {
namespace {

// Cells per point: 2 keeps the fullest cells of a scanned surface at a few
// points (fewer cells: more distances per query; more: more empty cells).
constexpr double kCellsPerPoint = 2.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The filter guess: the previous query's k-th best squared distance times
// this (neighbouring queries have similar spacing).
constexpr double kGuessWiden = 1.5;

// The 9 rows (dy, dz) of the 3x3x3 block, the point's own row first, then
// those sharing a face with it, then the others: the k-th best falls early.
constexpr int kBlockRows[9][2] = {{0, 0},  {-1, 0}, {1, 0},  {0, -1}, {0, 1},
                                  {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};

struct GridPoint {
  double c[3];
  uint32_t j;
};

// Cells along each axis for cells of size 1 / inv (index floor(e * inv) is the
// last), as a double so that the product cannot overflow.
double CellCount(const double e[3], double inv) {
  double n = 1;
  for (int a = 0; a < 3; ++a) n *= std::floor(e[a] * inv) + 1;
  return n;
}

}  // namespace

double NeighbourGridCell(const double e[3], size_t points) {
  double emax = 0;
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(e[a])) return 0;
    emax = std::max(emax, e[a]);
  }
  if (!(emax > 0)) return 0;
  // The finest cells within the budget: inv (cells per unit length) by
  // bisection between 1 / emax (at most 8 cells) and budget / emax (too many).
  const double budget = kCellsPerPoint * static_cast<double>(points) + 8;
  double inv_lo = 1.0 / emax, inv_hi = budget / emax;
  if (!std::isfinite(inv_hi) || !std::isfinite(emax * inv_hi)) return 0;
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(inv_lo * inv_hi);
    (CellCount(e, mid) <= budget ? inv_lo : inv_hi) = mid;
  }
  return 1.0 / inv_lo;
}

uint64_t NeighbourGridDenseCells(size_t points) {
  // The margin covers the rounding of floor(e / h) against floor(e * inv).
  return 2 * uint64_t(kCellsPerPoint * static_cast<double>(points) + 8) + 64;
}

bool GridNeighbours(std::span<const Vec3> positions, int k, uint32_t* out,
                    std::vector<uint32_t>* unresolved, uint64_t* work) {
  uint64_t counted = 0;  // distances and cells, added to *work at the end
  const size_t n = positions.size();
  double lo[3], hi[3], e[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = positions[0][a];
  for (const Vec3& p : positions) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  for (int a = 0; a < 3; ++a) e[a] = hi[a] - lo[a];
  const double h = NeighbourGridCell(e, n);
  if (!(h > 0)) return false;
  const CellGrid grid(positions, h, NeighbourGridDenseCells(n));
  // The index boundaries in space are lo + c h up to a few rounding errors
  // of |lo| + |hi|; this margin is ~10^4 times larger.
  double eps = 0;
  for (int a = 0; a < 3; ++a) eps = std::max(eps, 1e-12 * ((std::fabs(lo[a]) + std::fabs(hi[a])) + e[a]));
  std::vector<GridPoint> pts(n);
  for (size_t q = 0; q < n; ++q) {
    const uint32_t j = grid.order()[q];
    pts[q] = {{positions[j].x, positions[j].y, positions[j].z}, j};
  }
  bool crowded = false;
  grid.ForEachCell([&](const int64_t*, uint32_t first, uint32_t last) {
    crowded = crowded || last - first > kMaxGridCellPoints;
  });
  counted += n;
  if (crowded) {
    if (work) *work += counted;
    return false;
  }
  unresolved->clear();
  // Candidates of the current cell's 3x3x3 block, gathered once for all its
  // queries (structure of arrays: the distance loop vectorizes).
  std::vector<double> bx, by, bz, bd;
  std::vector<uint32_t> bj, bi;
  const size_t block_max = 27 * size_t{kMaxGridCellPoints};
  bx.reserve(block_max);
  by.reserve(block_max);
  bz.reserve(block_max);
  bj.reserve(block_max);
  bd.resize(block_max);
  bi.resize(block_max);
  double last_worst = kInf;
  grid.ForEachCell([&](const int64_t* c, uint32_t first, uint32_t last) {
    bx.clear();
    by.clear();
    bz.clear();
    bj.clear();
    for (const auto& [dy, dz] : kBlockRows) {
      uint32_t b = 0, end = 0;
      grid.Row(c[0] - 1, c[0] + 1, c[1] + dy, c[2] + dz, &b, &end);
      for (uint32_t s = b; s < end; ++s) {
        bx.push_back(pts[s].c[0]);
        by.push_back(pts[s].c[1]);
        bz.push_back(pts[s].c[2]);
        bj.push_back(pts[s].j);
      }
    }
    const size_t m = bj.size();
    counted += 9 + m * (last - first);
    for (size_t t = first; t < last; ++t) {
      const GridPoint& q = pts[t];
      const double qx = q.c[0], qy = q.c[1], qz = q.c[2];
      for (size_t s = 0; s < m; ++s) {
        const double dx = qx - bx[s], dy = qy - by[s], dz = qz - bz[s];
        bd[s] = (dx * dx + dy * dy) + dz * dz;
      }
      // Insertion into the best k is the costly (branchy) step, so the
      // candidates are first filtered without branches by a guess of the k-th
      // best: the previous query's, widened. With at least k candidates
      // within the guess, the k best are among them; otherwise all are kept.
      KnnBest best(k, q.j);
      size_t kept = 0;
      const double guess = kGuessWiden * last_worst;
      for (size_t s = 0; s < m; ++s) {
        bi[kept] = static_cast<uint32_t>(s);
        kept += size_t{bd[s] <= guess} & size_t{bj[s] != q.j};
      }
      if (kept < static_cast<size_t>(k)) {
        kept = 0;
        for (size_t s = 0; s < m; ++s) {
          bi[kept] = static_cast<uint32_t>(s);
          kept += bj[s] != q.j;
        }
      }
      for (size_t r = 0; r < kept; ++r) {
        const uint32_t s = bi[r];
        if (bd[s] <= best.Worst()) best.Consider(bj[s], bd[s]);
      }
      // Points [b, end) of the sorted array (rings beyond the block).
      auto scan = [&](size_t b, size_t end) {
        counted += 1 + (end - b);
        for (size_t s = b; s < end; ++s) {
          const GridPoint& p = pts[s];
          const double dx = qx - p.c[0], dy = qy - p.c[1], dz = qz - p.c[2];
          const double d = (dx * dx + dy * dy) + dz * dz;
          if (d > best.Worst()) continue;
          best.Consider(p.j, d);
        }
      };
      bool resolved = false;
      for (int64_t r = 1; r <= kMaxGridRing && !resolved; ++r) {
        if (r >= 2) {
          grid.ForEachRingRow(c, r, [&](uint32_t b, uint32_t end, uint64_t) { scan(b, end); });
        }
        // The gap from q to the cells beyond ring r, lowered by the margin.
        const double gap = grid.RingGap(Vec3{qx, qy, qz}, c, r) - eps;
        resolved = gap == kInf || (gap > 0 && gap * gap > best.Worst());
      }
      if (std::isfinite(best.Worst())) last_worst = best.Worst();
      if (resolved) {
        best.Write(RowOf(out, q.j, k));
      } else {
        unresolved->push_back(q.j);
      }
    }
  });
  std::sort(unresolved->begin(), unresolved->end());
  if (work) *work += counted;
  return true;
}

}  // namespace csrbf::geom
