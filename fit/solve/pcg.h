// Internal: preconditioned conjugate gradients on the full symmetric CSRBF
// matrix (algorithms.md §5.1), with the matrix-vector product split across
// threads by fixed row blocks: every row sum and every dot product is formed
// in an order that depends only on the problem, so the solution is
// bit-identical for any thread count.
#ifndef CSRBF_FIT_SOLVE_PCG_H_
#define CSRBF_FIT_SOLVE_PCG_H_

#include <Eigen/Core>

#include <vector>

#include "csrbf/status.h"
#include "fit/solve/assemble.h"

namespace csrbf {

// The preconditioner M^-1 applied to a residual.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  virtual void Apply(const double* r, double* z) const = 0;
};

// M = diag(Phi).
class JacobiPreconditioner final : public Preconditioner {
 public:
  explicit JacobiPreconditioner(const CsrbfMatrix& full);
  void Apply(const double* r, double* z) const override;

 private:
  std::vector<double> inverse_diagonal_;
};

// M = S^-1 L L^T S^-1 with L the IC(0) factor (no fill: the pattern of
// Phi's lower triangle, natural ordering; the caller orders the centers
// spatially) of S Phi S + shift I. L is kept in float32 with float64
// accumulation for the solves: the
// triangular solves read half the bytes, and M stays an exactly symmetric
// positive definite operator (the same rounded L is used forwards and
// backwards), which is all CG needs of it.
class IncompleteCholeskyPreconditioner final : public Preconditioner {
 public:
  // kNumericalFailure when the factorization breaks down (Phi not SPD).
  Status Compute(const CsrbfMatrix& full, double initial_shift);
  void Apply(const double* r, double* z) const override;
  double shift() const { return shift_; }  // the shift that factored

 private:
  double shift_ = 0;
  std::vector<int> col_start_;    // n + 1: L by column, the diagonal first
  std::vector<int> row_;
  std::vector<float> value_;      // L (the diagonal's float entry unused)
  std::vector<double> inverse_diagonal_;
  std::vector<double> scale_;     // S
};

struct PcgStats {
  int iterations = 0;
  double estimated_relative_residual = 0;  // recurrence |r| / |b| at exit
};

// Solves full * x = b from the starting point *x (zeros for a cold start),
// stopping when the recurrence residual |r| <= tolerance * |b|.
// kNumericalFailure: no convergence within max_iterations, or a breakdown
// (p^T Phi p <= 0 or not finite: Phi not numerically SPD).
Status SolvePcg(const CsrbfMatrix& full, const Eigen::VectorXd& b, const Preconditioner& m,
                double tolerance, int max_iterations, int threads, Eigen::VectorXd* x,
                PcgStats* stats);

// y = full * x on `threads` threads; returns x^T y (block-ordered sum).
double MultiplySymmetric(const CsrbfMatrix& full, const double* x, double* y, int threads);

}  // namespace csrbf

#endif  // CSRBF_FIT_SOLVE_PCG_H_
