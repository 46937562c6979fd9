// spec §10.12: decoder-side prediction of the coefficients (see the header).
#include "codec/coef/coef_prediction.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace csrbf {
namespace {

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

// spec §10.12.1: the centers and targets in interleaved order.
void CentersAndTargets(const CoefficientGeometry& g, uint32_t n, std::vector<Vec3>* c,
                       std::vector<double>* d) {
  c->resize(size_t{n} * 2);
  d->assign(size_t{n} * 2, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3& p = g.positions[i];
    const Vec3& nn = g.normals[i];
    const double s = std::ldexp(g.delta, -int(g.halvings.empty() ? 0 : g.halvings[i]));
    (*c)[2 * size_t{i}] = p;
    Vec3 off;
    off.x = p.x + s * nn.x;
    off.y = p.y + s * nn.y;
    off.z = p.z + s * nn.z;
    (*c)[2 * size_t{i} + 1] = off;
    (*d)[2 * size_t{i} + 1] = s;
  }
}

// Neighbour search on a grid of cells a little larger than sigma / 2 (so
// that two centers closer than sigma are never more than two cells apart per
// axis, whatever the rounding of the cell coordinates). The pair test itself
// is the spec's; the grid only decides which pairs are tested. Each pair is
// tested and stored once, in the row of its lower position.
Result<SparseRows> BuildRows(const std::vector<Vec3>& c, const CoefficientGeometry& g,
                             uint64_t max_pairs) {
  const size_t m = c.size();
  Vec3 lo = m ? c[0] : Vec3{};
  for (const Vec3& p : c) {
    lo.x = std::min(lo.x, p.x);
    lo.y = std::min(lo.y, p.y);
    lo.z = std::min(lo.z, p.z);
  }
  const double cell = 0.5 * g.sigma * (1.0 + 1.0 / 1024.0);
  constexpr double kMaxCell = double(int64_t{1} << 40);
  auto coord = [&](double v, double o) {
    const double k = std::floor((v - o) / cell);
    if (!(k > 0)) return int64_t{0};  // also NaN: a hostile center only costs candidates
    return int64_t(std::min(k, kMaxCell));
  };
  struct Item {
    int64_t kx, ky, kz;
    uint32_t t;
  };
  std::vector<Item> items(m);
  for (size_t t = 0; t < m; ++t)
    items[t] = {coord(c[t].x, lo.x), coord(c[t].y, lo.y), coord(c[t].z, lo.z), uint32_t(t)};
  auto key_less = [](const Item& a, const Item& b) {
    return std::tie(a.kx, a.ky, a.kz, a.t) < std::tie(b.kx, b.ky, b.kz, b.t);
  };
  std::vector<Item> sorted = items;
  std::sort(sorted.begin(), sorted.end(), key_less);

  // spec §10.12.1: rho = sqrt((dx^2 + dy^2) + dz^2) / sigma; a pair iff rho < 1.
  auto rho_of = [&](size_t t, size_t u) {
    const double ex = c[u].x - c[t].x, ey = c[u].y - c[t].y, ez = c[u].z - c[t].z;
    return std::sqrt(ex * ex + ey * ey + ez * ez) / g.sigma;
  };
  // Squared distances above this are surely not pairs (a shortcut only).
  const double reject = g.sigma * g.sigma * (1.0 + 1.0 / 4096.0);

  // For each t the pairs (t, u), u > t, ascending.
  const uint64_t max_tests =
      max_pairs >= (uint64_t{1} << 50) ? ~uint64_t{0} : 64 * max_pairs + 64 * uint64_t(m);
  uint64_t tests = 0;
  SparseRows rows;
  rows.diagonal = PredictionKernel(g.kernel, 0.0);
  rows.start.assign(m + 1, 0);
  // A decoder's budget is known: reserving it (untouched pages cost nothing)
  // keeps the peak at 12 bytes per pair instead of the ~3x of regrowth.
  if (max_pairs < (uint64_t{1} << 36)) {
    rows.col.reserve(max_pairs);
    rows.val.reserve(max_pairs);
  }
  std::vector<std::pair<uint32_t, double>> row;
  for (size_t t = 0; t < m; ++t) {
    const Item& it = items[t];
    row.clear();
    for (int64_t dx = -2; dx <= 2; ++dx) {
      for (int64_t dy = -2; dy <= 2; ++dy) {
        const Item first{it.kx + dx, it.ky + dy, it.kz - 2, 0};
        const Item last{it.kx + dx, it.ky + dy, it.kz + 2, ~0u};
        auto b = std::lower_bound(sorted.begin(), sorted.end(), first, key_less);
        auto e = std::upper_bound(b, sorted.end(), last, key_less);
        for (auto q = b; q != e; ++q) {
          if (q->t <= t) continue;
          // Candidate tests are bounded too: a hostile set can put many
          // centers in neighbouring cells that are still farther apart than sigma.
          if (++tests > max_tests) {
            return Status(ErrorCode::kLimitExceeded,
                          "COEF prediction: too many neighbour candidates for the payload size");
          }
          const Vec3& u = c[q->t];
          const double ex = u.x - c[t].x, ey = u.y - c[t].y, ez = u.z - c[t].z;
          if (ex * ex + ey * ey + ez * ez > reject) continue;
          const double rho = rho_of(t, q->t);
          if (rho < 1.0) row.emplace_back(q->t, PredictionKernel(g.kernel, rho));
        }
      }
    }
    if (rows.col.size() + row.size() > max_pairs) {
      return Status(ErrorCode::kLimitExceeded,
                    "COEF prediction: more than " + std::to_string(max_pairs) +
                        " neighbour pairs, the budget of spec §10.12.4 for this payload size");
    }
    std::sort(row.begin(), row.end());
    for (const auto& [u, v] : row) {
      rows.col.push_back(u);
      rows.val.push_back(v);
    }
    rows.start[t + 1] = rows.col.size();
  }
  return rows;
}

// spec §10.12.3, y = Phi x: row t is phi0 x[t], then its lower entries in
// ascending column (pushed into acc by the earlier rows), then its upper ones.
void Multiply(const SparseRows& a, const std::vector<double>& x, std::vector<double>* acc,
              std::vector<double>* y) {
  const size_t m = x.size();
  for (size_t t = 0; t < m; ++t) (*acc)[t] = a.diagonal * x[t];
  for (size_t t = 0; t < m; ++t) {
    double s = (*acc)[t];
    for (uint64_t k = a.start[t]; k < a.start[t + 1]; ++k) s = s + a.val[k] * x[a.col[k]];
    (*y)[t] = s;
    const double xt = x[t];
    for (uint64_t k = a.start[t]; k < a.start[t + 1]; ++k)
      (*acc)[a.col[k]] = (*acc)[a.col[k]] + a.val[k] * xt;
  }
}

// spec §10.12.3, z = M^-1 r with M = (D + L) D^-1 (D + U): a forward sweep
// over the columns below t (pushed forward, ascending), then a backward sweep
// over those above.
void Precondition(const SparseRows& a, const std::vector<double>& r, std::vector<double>* w,
                  std::vector<double>* z) {
  const size_t m = r.size();
  *w = r;  // w[t] accumulates r[t] - sum over s < t of A[t][s] w[s]
  for (size_t t = 0; t < m; ++t) {
    const double wt = (*w)[t] / a.diagonal;
    (*w)[t] = wt;
    for (uint64_t k = a.start[t]; k < a.start[t + 1]; ++k)
      (*w)[a.col[k]] = (*w)[a.col[k]] - a.val[k] * wt;
  }
  for (size_t t = m; t-- > 0;) {
    double acc = a.diagonal * (*w)[t];
    for (uint64_t k = a.start[t]; k < a.start[t + 1]; ++k) acc = acc - a.val[k] * (*z)[a.col[k]];
    (*z)[t] = acc / a.diagonal;
  }
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double acc = 0;
  for (size_t t = 0; t < a.size(); ++t) acc = acc + a[t] * b[t];
  return acc;
}

}  // namespace

double PredictionKernel(Kernel kernel, double rho) {
  const double a = 1.0 - rho;
  const double a2 = a * a;
  switch (kernel) {
    case Kernel::kC0:
      return a2;
    case Kernel::kC2:
      return (a2 * a2) * (4.0 * rho + 1.0);
    case Kernel::kC4:
      return ((a2 * a2) * a2) * ((35.0 * rho * rho + 18.0 * rho) + 3.0);
    case Kernel::kC6: {
      const double a4 = a2 * a2;
      return (a4 * a4) * (((32.0 * rho * rho * rho + 25.0 * rho * rho) + 8.0 * rho) + 1.0);
    }
  }
  return 0;
}

Result<std::vector<float>> PredictCoefficients(const CoefficientGeometry& g, uint32_t n,
                                               int iterations, uint64_t max_pairs,
                                               uint64_t* pairs) {
  std::vector<Vec3> c;
  std::vector<double> d;
  CentersAndTargets(g, n, &c, &d);
  CSRBF_ASSIGN_OR_RETURN(SparseRows a, BuildRows(c, g, max_pairs));
  if (pairs) *pairs = a.col.size();
  const size_t m = c.size();
  std::vector<double> x(m, 0.0), r = d, z(m), w(m), p(m), q(m), acc(m);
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
