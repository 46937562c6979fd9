// spec §10.12: decoder-side prediction of the coefficients (see the header).
#include "codec/coef/coef_prediction.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "fit/implicit/kernel_phi.h"

namespace csrbf {
namespace {

// Replaces every rho in `v` (all < 1: pairs) by phi(rho) (spec §10.12.1,
// §5.4): one loop per kernel, without calls or branches in it.
template <Kernel K>
void KernelValues(std::vector<double>* v) {
  for (double& x : *v) x = kernel_internal::Phi<K>(x);
}
void KernelValues(Kernel kernel, std::vector<double>* v) {
  switch (kernel) {
    case Kernel::kC0: return KernelValues<Kernel::kC0>(v);
    case Kernel::kC2: return KernelValues<Kernel::kC2>(v);
    case Kernel::kC4: return KernelValues<Kernel::kC4>(v);
    case Kernel::kC6: return KernelValues<Kernel::kC6>(v);
  }
}

// The sparse symmetric matrix Phi in interleaved order, stored as its upper
// triangle: for each row t the entries (u, A[t][u]) with u > t, in ascending
// u, and the common diagonal phi(0). The lower part of a row is the upper
// part of the earlier rows; the sweeps below visit it in ascending column
// order by pushing each row's contribution forward, so the sums are exactly
// those of spec §10.12.3.
struct SparseRows {
  std::vector<uint64_t> start;  // row t's upper part is [start[t], start[t + 1])
  std::vector<uint32_t> col;
  std::vector<double> val;
  double diagonal = 1;
};

// Neighbour search on a grid of cells a little larger than sigma / 2 (so
// that two centers closer than sigma are never more than two cells apart per
// axis, whatever the rounding of the cell coordinates). The pair test itself
// is the spec's; the grid only decides which pairs are tested. Each pair is
// tested and stored once, in the row of its lower position.
//
// The centers are sorted by (cell x, cell y, cell z, t), so the five cells
// (x, y, z - 2 .. z + 2) of one grid column are one contiguous run. When the
// bounding box holds few enough cells (kDenseCellsPerCenter per center) a
// dense table of run starts, filled by a counting sort, finds each run in
// O(1); otherwise (a sparse, possibly hostile, set) two binary searches do.
// Both give the same runs, so the same candidates, pairs and test counts.
constexpr uint64_t kDenseCellsPerCenter = 8;

struct SortedCenters {
  std::vector<int64_t> kx, ky, kz;  // cell of each center, by t
  std::vector<uint32_t> t;          // sorted order: the center at rank q
  std::vector<double> x, y, z;      // its coordinates, by rank (contiguous scans)
  // Dense table (empty when sparse): run start of cell (a, b, c) at
  // (a * ny + b) * nz + c, with one extra entry at the end.
  std::vector<uint32_t> cell_start;
  int64_t ny = 0, nz = 0;
  Vec3 lo;           // the grid origin
  double cell = 1;   // the cell size

  // The ranks [*first, *last) of the centers in cells (a, b, z0 .. z1); empty
  // when z0 > z1 or the column is outside the grid.
  void Run(int64_t a, int64_t b, int64_t z0, int64_t z1, size_t* first, size_t* last) const {
    if (!cell_start.empty()) {
      if (a < 0 || b < 0 || b >= ny || size_t((a * ny + b) * nz) >= cell_start.size() - 1) {
        *first = *last = 0;
        return;
      }
      z0 = std::max<int64_t>(z0, 0);
      z1 = std::min<int64_t>(z1, nz - 1);
      if (z0 > z1) {
        *first = *last = 0;
        return;
      }
      const int64_t base = (a * ny + b) * nz;
      *first = cell_start[size_t(base + z0)];
      *last = cell_start[size_t(base + z1 + 1)];
      return;
    }
    auto less = [&](size_t q, int64_t ka, int64_t kb, int64_t kc) {
      const uint32_t u = t[q];
      return std::tie(kx[u], ky[u], kz[u]) < std::tie(ka, kb, kc);
    };
    size_t lo = 0, hi = t.size();
    while (lo < hi) {  // first rank with cell >= (a, b, z0)
      const size_t mid = lo + (hi - lo) / 2;
      if (less(mid, a, b, z0)) lo = mid + 1; else hi = mid;
    }
    *first = lo;
    hi = t.size();
    while (lo < hi) {  // first rank with cell > (a, b, z1)
      const size_t mid = lo + (hi - lo) / 2;
      const uint32_t u = t[mid];
      if (!(std::tie(a, b, z1) < std::tie(kx[u], ky[u], kz[u]))) lo = mid + 1; else hi = mid;
    }
    *last = lo;
  }
};

SortedCenters SortCenters(const std::vector<Vec3>& c, double sigma, bool allow_dense) {
  const size_t m = c.size();
  Vec3 lo = m ? c[0] : Vec3{};
  for (const Vec3& p : c) {
    lo.x = std::min(lo.x, p.x);
    lo.y = std::min(lo.y, p.y);
    lo.z = std::min(lo.z, p.z);
  }
  const double cell = 0.5 * sigma * (1.0 + 1.0 / 1024.0);
  constexpr double kMaxCell = double(int64_t{1} << 40);
  auto coord = [&](double v, double o) {
    const double k = std::floor((v - o) / cell);
    if (!(k > 0)) return int64_t{0};  // also NaN: a hostile center only costs candidates
    return int64_t(std::min(k, kMaxCell));
  };
  SortedCenters s;
  s.lo = lo;
  s.cell = cell;
  s.kx.resize(m);
  s.ky.resize(m);
  s.kz.resize(m);
  int64_t nx = 1, ny = 1, nz = 1;
  for (size_t t = 0; t < m; ++t) {
    s.kx[t] = coord(c[t].x, lo.x);
    s.ky[t] = coord(c[t].y, lo.y);
    s.kz[t] = coord(c[t].z, lo.z);
    nx = std::max(nx, s.kx[t] + 1);
    ny = std::max(ny, s.ky[t] + 1);
    nz = std::max(nz, s.kz[t] + 1);
  }
  s.t.resize(m);
  // Dense when nx * ny * nz <= the cell budget (checked without overflow:
  // every factor is at most 2^40 + 1).
  const double cells = double(nx) * double(ny) * double(nz);
  const uint64_t budget = kDenseCellsPerCenter * uint64_t(m) + 64;
  if (allow_dense && cells <= double(budget)) {
    s.ny = ny;
    s.nz = nz;
    const size_t total = size_t(nx * ny * nz);
    s.cell_start.assign(total + 1, 0);
    auto index = [&](size_t t) { return size_t((s.kx[t] * ny + s.ky[t]) * nz + s.kz[t]); };
    for (size_t t = 0; t < m; ++t) ++s.cell_start[index(t) + 1];
    for (size_t k = 0; k < total; ++k) s.cell_start[k + 1] += s.cell_start[k];
    std::vector<uint32_t> fill(s.cell_start.begin(), s.cell_start.end() - 1);
    for (size_t t = 0; t < m; ++t) s.t[fill[index(t)]++] = uint32_t(t);  // stable: t ascending
  } else {
    for (size_t t = 0; t < m; ++t) s.t[t] = uint32_t(t);
    std::sort(s.t.begin(), s.t.end(), [&](uint32_t a, uint32_t b) {
      return std::tie(s.kx[a], s.ky[a], s.kz[a], a) < std::tie(s.kx[b], s.ky[b], s.kz[b], b);
    });
  }
  s.x.resize(m);
  s.y.resize(m);
  s.z.resize(m);
  for (size_t q = 0; q < m; ++q) {
    s.x[q] = c[s.t[q]].x;
    s.y[q] = c[s.t[q]].y;
    s.z[q] = c[s.t[q]].z;
  }
  return s;
}

Result<SparseRows> BuildRows(const std::vector<Vec3>& c, const CoefficientGeometry& g,
                             uint64_t max_pairs, bool allow_dense, uint64_t* tests_out) {
  const size_t m = c.size();
  const SortedCenters s = SortCenters(c, g.sigma, allow_dense);

  // Squared distances above this are surely not pairs (a shortcut only).
  const double reject = g.sigma * g.sigma * (1.0 + 1.0 / 4096.0);
  const uint64_t max_tests =
      max_pairs >= (uint64_t{1} << 50) ? ~uint64_t{0} : 64 * max_pairs + 64 * uint64_t(m);
  uint64_t local_tests = 0;
  uint64_t& tests = tests_out ? *tests_out : local_tests;
  tests = 0;
  SparseRows rows;
  rows.diagonal = kernel_internal::Phi(g.kernel, 0.0);
  rows.start.assign(m + 1, 0);
  // A decoder's budget is known: reserving it (untouched pages cost nothing)
  // keeps the peak at 12 bytes per pair instead of the ~3x of regrowth.
  if (max_pairs < (uint64_t{1} << 36)) {
    rows.col.reserve(max_pairs);
    rows.val.reserve(max_pairs);
  }
  std::vector<uint32_t> cand;
  // A surface center and its partner (positions 2i, 2i + 1) are usually in
  // the same cell and share almost all neighbours, so they share one scan and
  // one sort; otherwise (and for a last odd position) each scans alone.
  for (size_t t = 0; t < m;) {
    const size_t group = t + 1 < m && s.kx[t] == s.kx[t + 1] && s.ky[t] == s.ky[t + 1] &&
                                 s.kz[t] == s.kz[t + 1]
                             ? 2
                             : 1;
    const Vec3 c0 = c[t], c1 = c[t + group - 1];
    // Every pair of c1 is within sigma + |c1 - c0| of c0.
    const double sx = c1.x - c0.x, sy = c1.y - c0.y, sz = c1.z - c0.z;
    const double spread = std::sqrt(sx * sx + sy * sy + sz * sz);
    // In cell units the pair radius is below 2 (the cell is a little larger
    // than sigma / 2); the margin absorbs the rounding of the cell arithmetic.
    const double radius_cells = (g.sigma + spread) / s.cell + 1.0 / 256.0;
    // The center's position in cell units, to skip the cells of the 5 x 5 x 5
    // block that lie farther than the radius (a shortcut only: with a
    // non-finite or far-out position every cell of the block is scanned).
    const double fx = (c0.x - s.lo.x) / s.cell - double(s.kx[t]);
    const double fy = (c0.y - s.lo.y) / s.cell - double(s.ky[t]);
    const double fz = (c0.z - s.lo.z) / s.cell - double(s.kz[t]);
    const bool trim = fx >= 0 && fx <= 1 && fy >= 0 && fy <= 1 && fz >= 0 && fz <= 1 &&
                      std::isfinite(radius_cells);
    cand.clear();
    for (int64_t dx = -2; dx <= 2; ++dx) {
      // Gap from the center to the column's slab, in cell units.
      const double gx = dx < 0 ? fx + double(-dx - 1) : dx > 0 ? double(dx) - fx : 0.0;
      for (int64_t dy = -2; dy <= 2; ++dy) {
        const double gy = dy < 0 ? fy + double(-dy - 1) : dy > 0 ? double(dy) - fy : 0.0;
        int64_t z0 = s.kz[t] - 2, z1 = s.kz[t] + 2;
        if (trim) {
          const double left = radius_cells * radius_cells - (gx * gx + gy * gy);
          if (left < 0) continue;
          const double rz = std::sqrt(left);
          z0 = std::max(z0, s.kz[t] + int64_t(std::floor(fz - rz)));
          z1 = std::min(z1, s.kz[t] + int64_t(std::floor(fz + rz)));
        }
        size_t b = 0, e = 0;
        s.Run(s.kx[t] + dx, s.ky[t] + dy, z0, z1, &b, &e);
        // Branch-free scan: whether a candidate is later than t and close
        // enough is unpredictable, so both only decide whether the slot is kept.
        size_t kept = cand.size();
        cand.resize(kept + (e - b));
        uint32_t* out = cand.data();
        uint64_t later = 0;
        for (size_t q = b; q < e; ++q) {
          const uint32_t u = s.t[q];
          const double ex = s.x[q] - c0.x, ey = s.y[q] - c0.y, ez = s.z[q] - c0.z;
          const double fx1 = s.x[q] - c1.x, fy1 = s.y[q] - c1.y, fz1 = s.z[q] - c1.z;
          const bool near = (ex * ex + ey * ey + ez * ez <= reject) |
                            (fx1 * fx1 + fy1 * fy1 + fz1 * fz1 <= reject);
          out[kept] = u;
          const bool after = u > t;
          later += after;
          kept += size_t(after & near);
        }
        cand.resize(kept);
        // Candidate tests are bounded too: a hostile set can put many
        // centers in neighbouring cells that are still farther apart than sigma.
        tests += later * group;
        if (tests > max_tests) {
          return Status(ErrorCode::kLimitExceeded,
                        "COEF prediction: too many neighbour candidates for the payload size");
        }
      }
    }
    std::sort(cand.begin(), cand.end());
    for (size_t row = t; row < t + group; ++row) {
      const Vec3 cr = c[row];
      for (const uint32_t u : cand) {
        if (u <= row) continue;
        // spec §10.12.1: rho = sqrt((ex^2 + ey^2) + ez^2) / sigma; a pair iff rho < 1.
        const double ex = c[u].x - cr.x, ey = c[u].y - cr.y, ez = c[u].z - cr.z;
        const double rho = std::sqrt(ex * ex + ey * ey + ez * ez) / g.sigma;
        if (!(rho < 1.0)) continue;
        if (rows.col.size() >= max_pairs) {
          return Status(ErrorCode::kLimitExceeded,
                        "COEF prediction: more than " + std::to_string(max_pairs) +
                            " neighbour pairs, the budget of spec §10.12.4 for this payload size");
        }
        rows.col.push_back(u);
        rows.val.push_back(rho);  // phi(rho) below, for all pairs at once
      }
      rows.start[row + 1] = rows.col.size();
    }
    t += group;
  }
  KernelValues(g.kernel, &rows.val);
  return rows;
}

// spec §10.12.3, y = Phi x: row t is phi0 x[t], then its lower entries in
// ascending column (pushed into acc by the earlier rows), then its upper ones.
// One pass over the stored pairs: row t reads its upper entries for y[t] and
// pushes the same entries into the later rows' acc.
void Multiply(const SparseRows& a, const std::vector<double>& x, std::vector<double>* acc,
              std::vector<double>* y) {
  const size_t m = x.size();
  double* ac = acc->data();
  const double* xv = x.data();
  const uint32_t* col = a.col.data();
  const double* val = a.val.data();
  for (size_t t = 0; t < m; ++t) ac[t] = a.diagonal * xv[t];
  for (size_t t = 0; t < m; ++t) {
    double s = ac[t];
    const double xt = xv[t];
    for (uint64_t k = a.start[t]; k < a.start[t + 1]; ++k) {
      const uint32_t u = col[k];
      s = s + val[k] * xv[u];
      ac[u] = ac[u] + val[k] * xt;
    }
    (*y)[t] = s;
  }
}

// spec §10.12.3: the relaxation factor omega of the block SSOR
// preconditioner, chosen by measurement (BENCHMARKS.md, "Measurements behind
// the format"). A power-of-two fraction, so it is exact in binary64.
constexpr double kRelaxation = 0.625;

// spec §10.12.3, z = M^-1 r, block symmetric SOR over the 2 x 2 blocks
// {2i, 2i + 1} (a surface center and its partner, so close that point
// Gauss-Seidel converges slowly on the pair): M = (B/w + L) (B/w)^-1 (B/w + U)
// with B the blocks [[phi0, a_i], [a_i, phi0]] and w = kRelaxation. The
// partner entry, when it is a pair,
// is the first stored entry of row 2i (rows are ascending and 2i + 1 is the
// smallest column above 2i); the sweeps skip it and use a_i instead.
//
// Forward: w starts as r; once block i is solved its two rows push their
// entries above the block into the later rows (in ascending source order,
// the spec's ascending u). Backward: block i gathers the rows' entries above
// the block from z, ascending.
void Precondition(const SparseRows& a, const std::vector<double>& r, std::vector<double>* w,
                  std::vector<double>* z) {
  const size_t m = r.size();
  *w = r;
  double* wv = w->data();
  double* zv = z->data();
  const uint32_t* col = a.col.data();
  const double* val = a.val.data();
  const double d = a.diagonal;
  // spec §10.12.3: a_i and the first entry above the block of row 2i.
  auto block = [&](size_t t0, double* ai, double* det, uint64_t* k0) {
    *k0 = a.start[t0];
    *ai = 0;
    if (*k0 < a.start[t0 + 1] && col[*k0] == t0 + 1) {
      const double v = val[*k0];
      ++*k0;
      if (d * d - v * v > 0) *ai = v;  // else (coincident partner) a_i = 0
    }
    *det = d * d - *ai * *ai;
  };
  for (size_t t0 = 0; t0 + 1 < m; t0 += 2) {
    const size_t t1 = t0 + 1;
    double ai = 0, det = 1;
    uint64_t k0 = 0;
    block(t0, &ai, &det, &k0);
    const double b0 = wv[t0], b1 = wv[t1];
    const double x0 = kRelaxation * ((d * b0 - ai * b1) / det);
    const double x1 = kRelaxation * ((d * b1 - ai * b0) / det);
    wv[t0] = x0;
    wv[t1] = x1;
    for (uint64_t k = k0; k < a.start[t0 + 1]; ++k) wv[col[k]] = wv[col[k]] - val[k] * x0;
    for (uint64_t k = a.start[t1]; k < a.start[t1 + 1]; ++k) wv[col[k]] = wv[col[k]] - val[k] * x1;
  }
  for (size_t t0 = m; t0 >= 2;) {
    t0 -= 2;
    const size_t t1 = t0 + 1;
    double ai = 0, det = 1;
    uint64_t k0 = 0;
    block(t0, &ai, &det, &k0);
    double c0 = (d * wv[t0] + ai * wv[t1]) / kRelaxation;
    double c1 = (ai * wv[t0] + d * wv[t1]) / kRelaxation;
    // The two sums are independent chains of dependent subtractions: running
    // them side by side (each in its own ascending order) hides the latency.
    uint64_t k = k0, j = a.start[t1];
    const uint64_t e0 = a.start[t0 + 1], e1 = a.start[t1 + 1];
    for (; k < e0 && j < e1; ++k, ++j) {
      c0 = c0 - val[k] * zv[col[k]];
      c1 = c1 - val[j] * zv[col[j]];
    }
    for (; k < e0; ++k) c0 = c0 - val[k] * zv[col[k]];
    for (; j < e1; ++j) c1 = c1 - val[j] * zv[col[j]];
    zv[t0] = kRelaxation * ((d * c0 - ai * c1) / det);
    zv[t1] = kRelaxation * ((d * c1 - ai * c0) / det);
  }
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double acc = 0;
  for (size_t t = 0; t < a.size(); ++t) acc = acc + a[t] * b[t];
  return acc;
}

}  // namespace

Result<std::vector<float>> PredictCoefficients(const CoefficientGeometry& g, uint32_t n,
                                               int iterations, uint64_t max_pairs,
                                               uint64_t* pairs, bool dense_grid,
                                               uint64_t* candidate_tests) {
  // spec §10.12.1: C and D are the centers and targets of §5.3 reordered:
  // t = 2i is surface center i, t = 2i + 1 its partner N + i. The copy
  // keeps the pair search's reads contiguous.
  const size_t m = 2 * size_t{n};
  std::vector<Vec3> c(m);
  std::vector<double> x(m, 0.0), r(m), z(m), w(m), p(m), q(m), acc(m);
  for (size_t t = 0; t < m; ++t) {
    c[t] = g.centers[(t >> 1) + (t & 1) * n];
    r[t] = g.targets[(t >> 1) + (t & 1) * n];  // r = D
  }
  CSRBF_ASSIGN_OR_RETURN(SparseRows a, BuildRows(c, g, max_pairs, dense_grid, candidate_tests));
  if (pairs) *pairs = a.col.size();
  Precondition(a, r, &w, &z);
  p = z;
  double rz = Dot(r, z);
  for (int it = 0; it < iterations; ++it) {
    // spec §10.12.3: stop early (keeping x) when a step is not defined.
    if (!(rz > 0) || !std::isfinite(rz)) break;
    Multiply(a, p, &acc, &q);
    const double pq = Dot(p, q);
    if (!(pq > 0) || !std::isfinite(pq)) break;
    const double alpha = rz / pq;
    for (size_t t = 0; t < m; ++t) x[t] = x[t] + alpha * p[t];
    if (it + 1 == iterations) break;  // r, z, p no longer influence x
    for (size_t t = 0; t < m; ++t) r[t] = r[t] - alpha * q[t];
    Precondition(a, r, &w, &z);
    const double rz_new = Dot(r, z);
    const double beta = rz_new / rz;
    for (size_t t = 0; t < m; ++t) p[t] = z[t] + beta * p[t];
    rz = rz_new;
  }
  std::vector<float> out(m);
  for (size_t t = 0; t < m; ++t) {
    // spec §10.12.3: a value binary32 cannot hold predicts 0.
    out[t] = std::isfinite(x[t]) && std::fabs(x[t]) <= double(FLT_MAX) ? float(x[t]) : 0.0f;
  }
  return out;
}

}  // namespace csrbf
