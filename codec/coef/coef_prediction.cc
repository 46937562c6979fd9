// spec §10.12: decoder-side prediction of the coefficients (see the header).
#include "codec/coef/coef_prediction.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "fit/implicit/kernel_phi.h"
#include "format/cell_grid.h"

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
// tested and stored once, in the row of its lower position. The grid keeps a
// table of run starts when the bounding box holds few enough cells
// (kDenseCellsPerCenter per center) and sorted cell keys otherwise (a sparse,
// possibly hostile, set); both give the same runs, so the same candidates,
// pairs and test counts.
constexpr uint64_t kDenseCellsPerCenter = 8;

Result<SparseRows> BuildRows(const std::vector<Vec3>& c, const CoefficientGeometry& g,
                             uint64_t max_pairs, bool allow_dense, uint64_t* tests_out) {
  const size_t m = c.size();
  const double cell = 0.5 * g.sigma * (1.0 + 1.0 / 1024.0);
  const CellGrid grid(c, cell, allow_dense ? kDenseCellsPerCenter * uint64_t(m) + 64 : 0);
  // Coordinates by rank: the scans read contiguous memory.
  std::vector<double> sx(m), sy(m), sz(m);
  for (size_t q = 0; q < m; ++q) {
    const Vec3& p = c[grid.order()[q]];
    sx[q] = p.x;
    sy[q] = p.y;
    sz[q] = p.z;
  }
  auto cell_of = [&grid](const Vec3& p, int64_t* k) {
    for (int a = 0; a < 3; ++a) k[a] = grid.Coord(p[a], a);
  };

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
  // keeps the peak at 12 bytes per pair instead of the ~3x of regrowth. Not
  // beyond 1/64 of the address space: 48 x a payload of up to 2^30 bytes
  // (spec §10.12.4) exceeds a 32-bit size_t.
  constexpr uint64_t kMaxReservedPairs =
      std::min<uint64_t>(uint64_t{1} << 36, std::numeric_limits<size_t>::max() / 64);
  if (max_pairs < kMaxReservedPairs) {
    rows.col.reserve(static_cast<size_t>(max_pairs));  // < kMaxReservedPairs: fits
    rows.val.reserve(static_cast<size_t>(max_pairs));
  }
  std::vector<uint32_t> cand;
  // A surface center and its partner (positions 2i, 2i + 1) are usually in
  // the same cell and share almost all neighbours, so they share one scan and
  // one sort; otherwise (and for a last odd position) each scans alone.
  for (size_t t = 0; t < m;) {
    int64_t k[3], k1[3] = {-1, -1, -1};
    cell_of(c[t], k);
    if (t + 1 < m) cell_of(c[t + 1], k1);
    const size_t group = k[0] == k1[0] && k[1] == k1[1] && k[2] == k1[2] ? 2 : 1;
    const Vec3 c0 = c[t], c1 = c[t + group - 1];
    // Every pair of c1 is within sigma + |c1 - c0| of c0.
    const double ux = c1.x - c0.x, uy = c1.y - c0.y, uz = c1.z - c0.z;
    const double spread = std::sqrt(ux * ux + uy * uy + uz * uz);
    // In cell units the pair radius is below 2 (the cell is a little larger
    // than sigma / 2); the margin absorbs the rounding of the cell arithmetic.
    const double radius_cells = (g.sigma + spread) / cell + 1.0 / 256.0;
    // The center's position in cell units, to skip the cells of the 5 x 5 x 5
    // block that lie farther than the radius (a shortcut only: with a
    // non-finite or far-out position every cell of the block is scanned).
    double f[3];
    bool trim = std::isfinite(radius_cells);
    for (int a = 0; a < 3; ++a) {
      f[a] = (c0[a] - grid.origin()[a]) / cell - double(k[a]);
      trim = trim && f[a] >= 0 && f[a] <= 1;
    }
    // Gap from the center to the slab of cells at offset d on one axis, in
    // cell units.
    auto gap = [&f](int a, int64_t d) {
      return d < 0 ? f[a] + double(-d - 1) : d > 0 ? double(d) - f[a] : 0.0;
    };
    cand.clear();
    for (int64_t dz = -2; dz <= 2; ++dz) {
      const double gz = gap(2, dz);
      for (int64_t dy = -2; dy <= 2; ++dy) {
        const double gy = gap(1, dy);
        int64_t x0 = k[0] - 2, x1 = k[0] + 2;
        if (trim) {
          const double left = radius_cells * radius_cells - (gz * gz + gy * gy);
          if (left < 0) continue;
          const double rx = std::sqrt(left);
          x0 = std::max(x0, k[0] + int64_t(std::floor(f[0] - rx)));
          x1 = std::min(x1, k[0] + int64_t(std::floor(f[0] + rx)));
        }
        uint32_t b = 0, e = 0;
        grid.Row(x0, x1, k[1] + dy, k[2] + dz, &b, &e);
        // Branch-free scan: whether a candidate is later than t and close
        // enough is unpredictable, so both only decide whether the slot is kept.
        size_t kept = cand.size();
        cand.resize(kept + (e - b));
        uint32_t* out = cand.data();
        uint64_t later = 0;
        for (uint32_t q = b; q < e; ++q) {
          const uint32_t u = grid.order()[q];
          const double ex = sx[q] - c0.x, ey = sy[q] - c0.y, ez = sz[q] - c0.z;
          const double fx1 = sx[q] - c1.x, fy1 = sy[q] - c1.y, fz1 = sz[q] - c1.z;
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
