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
#include <array>
#include <cmath>
#include <limits>

#include "codec/geom/knn_best.h"
#include "codec/geom/normal_neighbours.h"

namespace csrbf::geom {
namespace {

// Cells per point: 2 keeps the fullest cells of a scanned surface at a few
// points (fewer cells: more distances per query; more: more empty cells).
constexpr double kCellsPerPoint = 2.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The filter guess: the previous query's k-th best squared distance times
// this (neighbouring queries have similar spacing).
constexpr double kGuessWiden = 1.5;

// The 27 cells of the 3x3x3 block by rank (number of nonzero offsets: 0 own,
// 1 face, 2 edge, 3 corner).
struct Offset {
  int o[3];
  int rank;
};
constexpr std::array<Offset, 27> kBlockOrder = [] {
  std::array<Offset, 27> t{};
  int n = 0;
  for (int rank = 0; rank <= 3; ++rank)
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
          if ((x != 0) + (y != 0) + (z != 0) == rank) t[n++] = {{x, y, z}, rank};
  return t;
}();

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
  double emax = 0;
  for (int a = 0; a < 3; ++a) {
    e[a] = hi[a] - lo[a];
    if (!std::isfinite(e[a])) return false;
    emax = std::max(emax, e[a]);
  }
  if (!(emax > 0)) return false;
  // The finest cells within the budget: inv (cells per unit length) by
  // bisection between 1 / emax (at most 8 cells) and budget / emax (too many).
  const double budget = kCellsPerPoint * static_cast<double>(n) + 8;
  double inv_lo = 1.0 / emax, inv_hi = budget / emax;
  if (!std::isfinite(inv_hi) || !std::isfinite(emax * inv_hi)) return false;
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(inv_lo * inv_hi);
    (CellCount(e, mid) <= budget ? inv_lo : inv_hi) = mid;
  }
  const double inv = inv_lo, h = 1.0 / inv;
  uint32_t g[3];
  double eps[3];
  for (int a = 0; a < 3; ++a) {
    g[a] = static_cast<uint32_t>(std::floor(e[a] * inv)) + 1;
    // The index boundaries in space are lo + c h up to a few rounding errors
    // of |lo| + |hi|; this margin is ~10^4 times larger.
    eps[a] = 1e-12 * ((std::fabs(lo[a]) + std::fabs(hi[a])) + e[a]);
  }
  const size_t cells = size_t{g[0]} * g[1] * g[2];
  auto index = [&](const Vec3& p, int a) {
    const double t = (p[a] - lo[a]) * inv;  // >= 0; monotone in p[a]
    const uint32_t c = t < static_cast<double>(g[a]) ? static_cast<uint32_t>(t) : g[a] - 1;
    return std::min(c, g[a] - 1);
  };
  // Counting sort by cell (x fastest), stable in j.
  std::vector<uint32_t> start(cells + 1, 0);
  std::vector<uint32_t> cell_of(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = positions[i];
    cell_of[i] = static_cast<uint32_t>((size_t{index(p, 2)} * g[1] + index(p, 1)) * g[0] + index(p, 0));
    ++start[cell_of[i] + 1];
  }
  for (size_t c = 0; c < cells; ++c) {
    if (start[c + 1] > kMaxGridCellPoints) {
      if (work) *work += cells;
      return false;
    }
    start[c + 1] += start[c];
  }
  counted += cells;
  std::vector<GridPoint> pts(n);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < n; ++i) {
      const Vec3& p = positions[i];
      pts[fill[cell_of[i]]++] = {{p.x, p.y, p.z}, static_cast<uint32_t>(i)};
    }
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
  for (size_t cell = 0; cell < cells; ++cell) {
    if (start[cell] == start[cell + 1]) continue;
    const int64_t c[3] = {static_cast<int64_t>(cell % g[0]), static_cast<int64_t>((cell / g[0]) % g[1]),
                          static_cast<int64_t>(cell / (size_t{g[0]} * g[1]))};
    bx.clear();
    by.clear();
    bz.clear();
    bj.clear();
    // Own cell first, then faces, edges, corners: the k-th best falls early.
    for (const Offset& off : kBlockOrder) {
      const int64_t x = c[0] + off.o[0], y = c[1] + off.o[1], z = c[2] + off.o[2];
      if (x < 0 || y < 0 || z < 0 || x >= g[0] || y >= g[1] || z >= g[2]) continue;
      const size_t nc = (static_cast<size_t>(z) * g[1] + static_cast<size_t>(y)) * g[0] + static_cast<size_t>(x);
      for (uint32_t s = start[nc]; s < start[nc + 1]; ++s) {
        bx.push_back(pts[s].c[0]);
        by.push_back(pts[s].c[1]);
        bz.push_back(pts[s].c[2]);
        bj.push_back(pts[s].j);
      }
    }
    const size_t m = bj.size();
    counted += 27 + m * (start[cell + 1] - start[cell]);
    for (uint32_t t = start[cell]; t < start[cell + 1]; ++t) {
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
        kept += int(bd[s] <= guess) & int(bj[s] != q.j);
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
          // Ring r: the cells at Chebyshev distance r from c, row by row.
          const int64_t x0 = std::max<int64_t>(0, c[0] - r), x1 = std::min<int64_t>(g[0] - 1, c[0] + r);
          const int64_t y0 = std::max<int64_t>(0, c[1] - r), y1 = std::min<int64_t>(g[1] - 1, c[1] + r);
          const int64_t z0 = std::max<int64_t>(0, c[2] - r), z1 = std::min<int64_t>(g[2] - 1, c[2] + r);
          for (int64_t z = z0; z <= z1; ++z) {
            for (int64_t y = y0; y <= y1; ++y) {
              const size_t row = (static_cast<size_t>(z) * g[1] + static_cast<size_t>(y)) * g[0];
              if (std::abs(z - c[2]) == r || std::abs(y - c[1]) == r) {
                scan(start[row + x0], start[row + x1 + 1]);
              } else {
                if (c[0] - r >= 0) scan(start[row + c[0] - r], start[row + c[0] - r + 1]);
                if (c[0] + r < g[0]) scan(start[row + c[0] + r], start[row + c[0] + r + 1]);
              }
            }
          }
        }
        // The gap from q to the cells beyond ring r, lowered by the margin.
        double gap = kInf;
        bool more = false;
        for (int a = 0; a < 3; ++a) {
          if (c[a] - r > 0) {
            more = true;
            gap = std::min(gap, (q.c[a] - (lo[a] + static_cast<double>(c[a] - r) * h)) - eps[a]);
          }
          if (c[a] + r + 1 < g[a]) {
            more = true;
            gap = std::min(gap, ((lo[a] + static_cast<double>(c[a] + r + 1) * h) - q.c[a]) - eps[a]);
          }
        }
        resolved = !more || (gap > 0 && gap * gap > best.Worst());
      }
      if (std::isfinite(best.Worst())) last_worst = best.Worst();
      if (resolved) {
        best.Write(out + size_t{q.j} * k);
      } else {
        unresolved->push_back(q.j);
      }
    }
  }
  std::sort(unresolved->begin(), unresolved->end());
  if (work) *work += counted;
  return true;
}

}  // namespace csrbf::geom
