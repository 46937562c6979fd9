// Least-squares CSRBF coefficients over every input point (csrbf_fit.h).
//
// The system is the stacked sparse matrix A = [A_data; sqrt(w) Phi] with
// A_data[k][j] = phi(|x_k - c_j| / sigma), right-hand side [0; sqrt(w) d].
// It is solved by CG on the normal equations A^T A lambda = A^T b without
// forming A^T A (which would hold the center pairs within 2 sigma, about 8
// times Phi's nonzeros), warm-started from the interpolating solution, with
// the preconditioner (M M)^-1, M = IC(0) of Phi (pcg.h, the interpolating
// solve's own factor on the same Morton order). Why: in the variables
// y = Phi lambda (f at the centers) the system is [A_data Phi^-1; I], whose
// second block is the identity and whose first evaluates the cardinal
// functions at the data points, so it is well conditioned; (M M)^-1 is that
// change of variables approximately. Against the column-norm (Jacobi)
// preconditioner it reaches in about 10 steps what Jacobi reaches in 300
// (BENCHMARKS.md "Least-squares coefficients").
//
// The products run on FitOptions::threads threads over fixed row blocks with
// block-ordered sums (parallel.h), so lambda is bit-identical for any thread
// count.
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/kernel.h"
#include "csrbf/limits.h"
#include "fit/neighbours/kd_tree.h"
#include "fit/solve/assemble.h"
#include "fit/solve/pcg.h"
#include "fit/solve/spatial_order.h"
#include "format/parallel_blocks.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using Clock = std::chrono::steady_clock;

bool Finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

Status Check(std::span<const Vec3> centers, std::span<const double> targets,
             std::span<const Vec3> data, const FitOptions& fit, const LeastSquaresOptions& ls,
             std::span<const double> initial) {
  auto invalid = [](const std::string& what) {
    return Status(ErrorCode::kInvalidArgument, "SolveCsrbfLeastSquares: " + what);
  };
  if (targets.size() != centers.size()) return invalid("centers and targets differ in count");
  if (!initial.empty() && initial.size() != centers.size())
    return invalid("initial has " + std::to_string(initial.size()) + " values for " +
                   std::to_string(centers.size()) + " centers");
  if (!KernelIsValid(fit.kernel)) return invalid("unknown kernel");
  if (!(std::isfinite(fit.sigma) && fit.sigma > 0)) return invalid("sigma must be finite and > 0");
  if (!(std::isfinite(ls.center_weight) && ls.center_weight > 0))
    return invalid("center_weight must be finite and > 0");
  if (!(std::isfinite(ls.tolerance) && ls.tolerance > 0)) return invalid("tolerance must be > 0");
  if (ls.max_iterations < 1) return invalid("max_iterations must be >= 1");
  if (centers.size() > 2 * size_t(kSpecMaxPoints))
    return Status(ErrorCode::kLimitExceeded, "SolveCsrbfLeastSquares: too many centers");
  for (size_t j = 0; j < centers.size(); ++j)
    if (!Finite(centers[j]) || !std::isfinite(targets[j]) ||
        (!initial.empty() && !std::isfinite(initial[j])))
      return invalid("center, target or initial value " + std::to_string(j) + " is not finite");
  for (size_t k = 0; k < data.size(); ++k)
    if (!Finite(data[k])) return invalid("data point " + std::to_string(k) + " is not finite");
  return Status::Ok();
}

// A sparse matrix by rows: row i holds (index[k], value[k]) for k in
// [start[i], start[i + 1]), indices ascending.
struct CompressedRows {
  size_t cols = 0;
  std::vector<size_t> start{0};
  std::vector<uint32_t> index;
  std::vector<double> value;
  size_t rows() const { return start.size() - 1; }
};

// y = m x on `threads` threads (fixed row blocks); returns |y|^2 summed in
// block order.
double Multiply(const CompressedRows& m, const double* x, double* y, int threads) {
  const size_t rows = m.rows(), blocks = SolveBlockCount(rows);
  std::vector<double> partial(blocks, 0.0);
  ParallelBlocks(blocks, threads, [&](size_t, size_t b0, size_t b1) {
    for (size_t b = b0; b < b1; ++b) {
      const size_t i0 = b * kSolveBlockRows, i1 = std::min(rows, i0 + kSolveBlockRows);
      double yy = 0;
      for (size_t i = i0; i < i1; ++i) {
        double s = 0;
        for (size_t k = m.start[i]; k < m.start[i + 1]; ++k) s += m.value[k] * x[m.index[k]];
        y[i] = s;
        yy += s * s;
      }
      partial[b] = yy;
    }
  });
  double yy = 0;
  for (double p : partial) yy += p;
  return yy;
}

// The data rows: phi(|x_k - c_j| / sigma) for the centers within sigma of
// each data point, built block by block on `threads` threads.
CompressedRows DataRows(std::span<const Vec3> centers, std::span<const Vec3> data,
                        const FitOptions& fit, int threads) {
  const KdTree tree(centers);
  const size_t blocks = SolveBlockCount(data.size());
  struct Block {
    std::vector<size_t> length;
    std::vector<std::pair<uint32_t, double>> entries;
  };
  std::vector<Block> parts(blocks);
  ParallelBlocks(blocks, threads, [&](size_t, size_t b0, size_t b1) {
    std::vector<std::pair<uint32_t, double>> near;
    for (size_t b = b0; b < b1; ++b) {
      Block& part = parts[b];
      const size_t k0 = b * kSolveBlockRows, k1 = std::min(data.size(), k0 + kSolveBlockRows);
      for (size_t k = k0; k < k1; ++k) {
        tree.Radius(data[k], fit.sigma * fit.sigma, &near);
        std::sort(near.begin(), near.end());
        size_t length = 0;
        for (const auto& [j, d2] : near) {
          const double r = std::sqrt(d2) / fit.sigma;
          if (r < 1) {
            part.entries.emplace_back(j, KernelValue(fit.kernel, r));
            ++length;
          }
        }
        part.length.push_back(length);
      }
    }
  });
  CompressedRows a;
  a.cols = centers.size();
  a.start.reserve(data.size() + 1);
  for (Block& part : parts) {
    for (size_t length : part.length) a.start.push_back(a.start.back() + length);
    for (const auto& [j, v] : part.entries) {
      a.index.push_back(j);
      a.value.push_back(v);
    }
    Block().length.swap(part.length);
    Block().entries.swap(part.entries);
  }
  return a;
}

// The transpose, rows ascending within each of its rows.
CompressedRows Transpose(const CompressedRows& a) {
  CompressedRows t;
  t.cols = a.rows();
  t.start.assign(a.cols + 1, 0);
  for (uint32_t j : a.index) ++t.start[j + 1];
  for (size_t j = 0; j < a.cols; ++j) t.start[j + 1] += t.start[j];
  t.index.resize(a.index.size());
  t.value.resize(a.value.size());
  std::vector<size_t> next(t.start.begin(), t.start.end() - 1);
  for (size_t i = 0; i < a.rows(); ++i) {
    for (size_t k = a.start[i]; k < a.start[i + 1]; ++k) {
      const size_t at = next[a.index[k]]++;
      t.index[at] = uint32_t(i);
      t.value[at] = a.value[k];
    }
  }
  return t;
}

double Dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// The stacked system over the ordered centers and its products.
struct Stacked {
  CompressedRows data, data_t;
  CsrbfMatrix phi;
  double row_weight = 1;
  int threads = 1;

  // r = b - A x as its two blocks.
  void Residual(const Eigen::VectorXd& x, const Eigen::VectorXd& weighted_targets,
                Eigen::VectorXd* rd, Eigen::VectorXd* rc) const {
    Multiply(data, x.data(), rd->data(), threads);
    *rd = -*rd;
    MultiplySymmetric(phi, x.data(), rc->data(), threads);
    *rc = weighted_targets - row_weight * *rc;
  }
  // g = A^T r; `scratch` has one value per center.
  void Gradient(const Eigen::VectorXd& rd, const Eigen::VectorXd& rc, Eigen::VectorXd* g,
                Eigen::VectorXd* scratch) const {
    Multiply(data_t, rd.data(), g->data(), threads);
    MultiplySymmetric(phi, rc.data(), scratch->data(), threads);
    *g += row_weight * *scratch;
  }
};

Result<std::vector<double>> SolveUnguarded(std::span<const Vec3> centers,
                                           std::span<const double> targets,
                                           std::span<const Vec3> data, const FitOptions& fit,
                                           const LeastSquaresOptions& ls,
                                           std::span<const double> initial, FitReport* report) {
  CSRBF_RETURN_IF_ERROR(Check(centers, targets, data, fit, ls, initial));
  const auto t0 = Clock::now();
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  FitReport local;
  FitReport& rep = report ? *report : local;
  rep = FitReport{};
  rep.centers = centers.size();
  rep.solver = "least-squares-cg-ichol";
  if (centers.empty()) return std::vector<double>{};

  // Index k is center order[k] throughout (SpatialOrder, as SolveCsrbf).
  const size_t m = centers.size();
  const std::vector<uint32_t> order = SpatialOrder(centers, fit.sigma);
  std::vector<Vec3> ordered(m);
  for (size_t k = 0; k < m; ++k) ordered[k] = centers[order[k]];
  Stacked a;
  a.threads = EffectiveThreads(fit.threads, data.size() + m);
  a.row_weight = std::sqrt(ls.center_weight);
  rep.threads = a.threads;
  CSRBF_RETURN_IF_ERROR(
      AssembleCsrbfMatrix(ordered, fit.kernel, fit.sigma, false, &a.phi, order, a.threads));
  a.data = DataRows(ordered, data, fit, a.threads);
  a.data_t = Transpose(a.data);
  rep.nnz = a.data.index.size() + size_t(a.phi.nonZeros());
  rep.assembly_seconds = since(t0);

  const auto tp = Clock::now();
  IncompleteCholeskyPreconditioner ic;
  std::unique_ptr<JacobiPreconditioner> jacobi;
  // The interpolating solve's shift (csrbf_solve.cc); Jacobi if IC(0)
  // breaks down at every shift.
  if (ic.Compute(a.phi, 1e-2).ok()) {
    rep.ic_shift = ic.shift();
  } else {
    jacobi = std::make_unique<JacobiPreconditioner>(a.phi);
    rep.solver = "least-squares-cg-jacobi";
  }
  const Preconditioner& pre = jacobi ? static_cast<const Preconditioner&>(*jacobi)
                                     : static_cast<const Preconditioner&>(ic);
  rep.factor_seconds = since(tp);

  const Eigen::Index mi = Eigen::Index(m), nd = Eigen::Index(data.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(mi), wd(mi);
  for (size_t k = 0; k < m; ++k) {
    if (!initial.empty()) x[Eigen::Index(k)] = initial[order[k]];
    wd[Eigen::Index(k)] = a.row_weight * targets[order[k]];
  }
  Eigen::VectorXd rd(nd), rc(mi), g(mi), z(mi), t(mi), p(mi), qd(nd), qc(mi);
  // |A^T b| (b = [0; sqrt(w) d]) scales the stopping rule, as the
  // normal equations' relative residual.
  Eigen::VectorXd zero_d = Eigen::VectorXd::Zero(nd);
  a.Gradient(zero_d, wd, &g, &t);
  const double norm_atb = g.norm();
  a.Residual(x, wd, &rd, &rc);
  const double start = std::sqrt(Dot(rd, rd) + Dot(rc, rc));
  a.Gradient(rd, rc, &g, &t);
  // z = (M M)^-1 g.
  auto precondition = [&] {
    pre.Apply(g.data(), t.data());
    pre.Apply(t.data(), z.data());
  };
  precondition();
  p = z;
  double gz = Dot(g, z);
  int it = 0;
  while (it < ls.max_iterations && g.norm() > ls.tolerance * norm_atb && gz > 0) {
    // q = A p in its two blocks.
    MultiplySymmetric(a.phi, p.data(), qc.data(), a.threads);
    qc *= a.row_weight;
    const double qq = Multiply(a.data, p.data(), qd.data(), a.threads) + Dot(qc, qc);
    if (!(qq > 0) || !std::isfinite(qq)) break;
    const double alpha = gz / qq;
    x += alpha * p;
    rd -= alpha * qd;
    rc -= alpha * qc;
    a.Gradient(rd, rc, &g, &t);
    precondition();
    const double gz_next = Dot(g, z);
    p = z + (gz_next / gz) * p;
    gz = gz_next;
    ++it;
  }
  if (!x.allFinite())
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbfLeastSquares: the solve diverged (non-finite coefficients)");
  // The iteration stops at its count without converging fully: that is
  // the intended use (a few steps from the interpolating fit), so it is
  // reported, not refused; a residual above the warm start's is.
  a.Residual(x, wd, &rd, &rc);
  const double end = std::sqrt(Dot(rd, rd) + Dot(rc, rc));
  if (!initial.empty() && end > start)
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbfLeastSquares: the residual grew from the initial guess");
  const double norm_b = wd.norm();
  rep.relative_residual = norm_b > 0 ? end / norm_b : end;
  rep.iterations = it;
  rep.seconds = since(t0);
  std::vector<double> lambda(m);
  for (size_t k = 0; k < m; ++k) lambda[order[k]] = x[Eigen::Index(k)];
  return lambda;
}

}  // namespace

Result<std::vector<double>> SolveCsrbfLeastSquares(std::span<const Vec3> centers,
                                                   std::span<const double> targets,
                                                   std::span<const Vec3> data,
                                                   const FitOptions& fit,
                                                   const LeastSquaresOptions& least_squares,
                                                   std::span<const double> initial,
                                                   FitReport* report) {
  return GuardApi("SolveCsrbfLeastSquares", [&] {
    return SolveUnguarded(centers, targets, data, fit, least_squares, initial, report);
  });
}

}  // namespace csrbf
