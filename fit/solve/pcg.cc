#include "fit/solve/pcg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "format/parallel_blocks.h"

namespace csrbf {
namespace {

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double Dot(const double* a, const double* b, size_t n) {
  double s = 0;
  for (size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

double MultiplySymmetric(const CsrbfMatrix& full, const double* x, double* y, int threads) {
  const size_t n = static_cast<size_t>(full.cols());
  const int* outer = full.outerIndexPtr();
  const int* inner = full.innerIndexPtr();
  const double* val = full.valuePtr();
  const size_t blocks = SolveBlockCount(n);
  std::vector<double> partial(blocks, 0.0);
  // Column j of a symmetric matrix is its row j: y_j is a dot product over
  // column j, so rows can be split freely.
  ParallelBlocks(blocks, threads, [&](size_t, size_t b0, size_t b1) {
    for (size_t bl = b0; bl < b1; ++bl) {
      const size_t j0 = bl * kSolveBlockRows, j1 = std::min(n, j0 + kSolveBlockRows);
      double xy = 0;
      for (size_t j = j0; j < j1; ++j) {
        double s = 0;
        for (int k = outer[j]; k < outer[j + 1]; ++k) s += val[k] * x[inner[k]];
        y[j] = s;
        xy += x[j] * s;
      }
      partial[bl] = xy;
    }
  });
  double xy = 0;
  for (double p : partial) xy += p;
  return xy;
}

JacobiPreconditioner::JacobiPreconditioner(const CsrbfMatrix& full) {
  const Eigen::Index n = full.cols();
  inverse_diagonal_.assign(static_cast<size_t>(n), 1.0);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double d = full.coeff(j, j);
    if (d > 0) inverse_diagonal_[static_cast<size_t>(j)] = 1.0 / d;
  }
}

void JacobiPreconditioner::Apply(const double* r, double* z) const {
  for (size_t i = 0; i < inverse_diagonal_.size(); ++i) z[i] = r[i] * inverse_diagonal_[i];
}

namespace {

// IC(0) of the lower triangle (pattern `start`/`row`, diagonal first in each
// column, rows sorted), left-looking: column j receives -L_jk L_ik for every
// earlier column k with L_jk != 0, found by a linked list of the columns
// whose next unprocessed row is j. `v` holds the scaled matrix on entry and
// L on success; false on a non-positive pivot.
bool FactorIc0(const std::vector<int>& start, const std::vector<int>& row, std::vector<double>* v) {
  const size_t n = start.size() - 1;
  std::vector<int> head(n, -1), next(n, -1), pos(n, 0), where(n, -1);
  double* val = v->data();
  for (size_t j = 0; j < n; ++j) {
    const int b = start[j], e = start[j + 1];
    for (int p = b; p < e; ++p) where[static_cast<size_t>(row[p])] = p;
    for (int k = head[j]; k != -1;) {
      const int k_next = next[static_cast<size_t>(k)];
      const int p = pos[static_cast<size_t>(k)];  // row[p] == j
      const int ke = start[static_cast<size_t>(k) + 1];
      const double ljk = val[p];
      for (int q = p; q < ke; ++q) {
        const int w = where[static_cast<size_t>(row[q])];
        if (w >= 0) val[w] -= val[q] * ljk;
      }
      if (p + 1 < ke) {
        pos[static_cast<size_t>(k)] = p + 1;
        const size_t r = static_cast<size_t>(row[p + 1]);
        next[static_cast<size_t>(k)] = head[r];
        head[r] = k;
      }
      k = k_next;
    }
    for (int p = b; p < e; ++p) where[static_cast<size_t>(row[p])] = -1;
    const double d = val[b];
    if (!(d > 0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    val[b] = ljj;
    for (int p = b + 1; p < e; ++p) val[p] /= ljj;
    if (b + 1 < e) {
      pos[j] = b + 1;
      const size_t r = static_cast<size_t>(row[b + 1]);
      next[j] = head[r];
      head[r] = static_cast<int>(j);
    }
  }
  return true;
}

}  // namespace

Status IncompleteCholeskyPreconditioner::Compute(const CsrbfMatrix& full, double initial_shift) {
  const size_t n = static_cast<size_t>(full.cols());
  const int* outer = full.outerIndexPtr();
  const int* inner = full.innerIndexPtr();
  const double* a = full.valuePtr();
  // Symmetric scaling S = diag(1 / sqrt(|row j|_2)) (as Eigen's
  // IncompleteCholesky): S Phi S has rows of similar size, so one shift
  // suits every row.
  scale_.assign(n, 1.0);
  for (size_t j = 0; j < n; ++j) {
    double ss = 0;
    for (int k = outer[j]; k < outer[j + 1]; ++k) ss += a[k] * a[k];
    if (ss > 0) scale_[j] = 1.0 / std::sqrt(std::sqrt(ss));
  }
  // The lower triangle: the suffix of each sorted column from its diagonal
  // (kept first in each column of L).
  std::vector<int>& start = col_start_;
  std::vector<int>& row = row_;
  start.assign(n + 1, 0);
  row.clear();
  row.reserve(static_cast<size_t>(full.nonZeros()) / 2 + n);
  std::vector<int> from(n);  // where column j's lower part starts in `full`
  for (size_t j = 0; j < n; ++j) {
    const int* first = std::lower_bound(inner + outer[j], inner + outer[j + 1], static_cast<int>(j));
    if (first == inner + outer[j + 1] || *first != static_cast<int>(j)) {
      return Status(ErrorCode::kNumericalFailure, "SolveCsrbf: Phi has no diagonal entry " +
                                                      std::to_string(j));
    }
    from[j] = static_cast<int>(first - inner);
    row.insert(row.end(), first, inner + outer[j + 1]);
    start[j + 1] = static_cast<int>(row.size());
  }
  // IC(0) of S Phi S + shift I, from initial_shift, doubling on every
  // breakdown. No unshifted attempt: on the bunny it breaks down (late, so
  // it costs a whole factorization); the caller's shift is small enough not
  // to cost iterations (csrbf_solve.cc).
  std::vector<double> l(row.size());
  double shift = initial_shift;
  bool ok = false;
  for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
    for (size_t j = 0; j < n; ++j) {
      for (int p = start[j], q = from[j]; p < start[j + 1]; ++p, ++q) {
        l[static_cast<size_t>(p)] = scale_[static_cast<size_t>(row[static_cast<size_t>(p)])] *
                                    a[q] * scale_[j];
      }
      l[static_cast<size_t>(start[j])] += shift;
    }
    ok = FactorIc0(start, row, &l);
    if (!ok) shift = shift > 0 ? 2 * shift : 1e-3;
  }
  if (!ok) {
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbf: incomplete Cholesky broke down at every shift (Phi not SPD?)");
  }
  value_.resize(l.size());
  inverse_diagonal_.resize(n);
  for (size_t j = 0; j < n; ++j) {
    inverse_diagonal_[j] = 1.0 / l[static_cast<size_t>(start[j])];
  }
  for (size_t p = 0; p < l.size(); ++p) value_[p] = static_cast<float>(l[p]);
  shift_ = shift;
  return Status::Ok();
}

void IncompleteCholeskyPreconditioner::Apply(const double* r, double* z) const {
  const size_t n = scale_.size();
  const int* cs = col_start_.data();
  const int* row = row_.data();
  const float* v = value_.data();
  for (size_t i = 0; i < n; ++i) z[i] = r[i] * scale_[i];
  // L y = S r, column by column (scatter).
  for (size_t j = 0; j < n; ++j) {
    const double yj = z[j] * inverse_diagonal_[j];
    z[j] = yj;
    for (int k = cs[j] + 1; k < cs[j + 1]; ++k) z[row[k]] -= static_cast<double>(v[k]) * yj;
  }
  // L^T x = y, column by column (dot products), in place.
  for (size_t j = n; j-- > 0;) {
    double s = z[j];
    for (int k = cs[j] + 1; k < cs[j + 1]; ++k) s -= static_cast<double>(v[k]) * z[row[k]];
    z[j] = s * inverse_diagonal_[j];
  }
  for (size_t i = 0; i < n; ++i) z[i] *= scale_[i];
}

Status SolvePcg(const CsrbfMatrix& full, const Eigen::VectorXd& b, const Preconditioner& m,
                double tolerance, int max_iterations, int threads, Eigen::VectorXd* x_out,
                PcgStats* stats) {
  const size_t n = static_cast<size_t>(b.size());
  Eigen::VectorXd& x = *x_out;
  *stats = PcgStats{};
  const double bb = Dot(b.data(), b.data(), n);
  if (bb == 0) {
    x.setZero();
    return Status::Ok();
  }
  const double threshold = tolerance * tolerance * bb;
  std::vector<double> r(n), z(n), p(n), q(n);
  MultiplySymmetric(full, x.data(), q.data(), threads);
  for (size_t i = 0; i < n; ++i) r[i] = b[static_cast<Eigen::Index>(i)] - q[i];
  double rr = Dot(r.data(), r.data(), n);
  int it = 0;
  if (rr > threshold) {
    m.Apply(r.data(), z.data());
    p = z;
    double rz = Dot(r.data(), z.data(), n);
    for (;;) {
      if (it >= max_iterations) {
        stats->iterations = it;
        stats->estimated_relative_residual = std::sqrt(rr / bb);
        return Status(ErrorCode::kNumericalFailure,
                      "SolveCsrbf: CG did not converge in " + std::to_string(it) +
                          " iterations (relative residual " + Sci(std::sqrt(rr / bb)) + ")");
      }
      const double pq = MultiplySymmetric(full, p.data(), q.data(), threads);
      if (!(pq > 0) || !std::isfinite(pq) || !(rz > 0)) {
        return Status(ErrorCode::kNumericalFailure,
                      "SolveCsrbf: CG breakdown at iteration " + std::to_string(it) +
                          " (p^T Phi p = " + Sci(pq) + "): Phi not numerically SPD");
      }
      const double alpha = rz / pq;
      rr = 0;
      for (size_t i = 0; i < n; ++i) {
        x[static_cast<Eigen::Index>(i)] += alpha * p[i];
        r[i] -= alpha * q[i];
        rr += r[i] * r[i];
      }
      ++it;
      if (rr <= threshold) break;
      m.Apply(r.data(), z.data());
      const double rz_new = Dot(r.data(), z.data(), n);
      const double beta = rz_new / rz;
      rz = rz_new;
      for (size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
  }
  stats->iterations = it;
  stats->estimated_relative_residual = std::sqrt(rr / bb);
  return Status::Ok();
}

}  // namespace csrbf
