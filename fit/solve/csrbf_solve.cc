// Sparse CSRBF system assembly and solve (paper eq. 2-4; algorithms.md §5.1).
//
// Assembly (assemble.h): a uniform grid gives the pairs within sigma;
// Phi_ij = phi(|c_i - c_j| / sigma) with the same kernel code the decoder
// evaluates. Only the lower triangle is stored for LDL^T; CG needs both.
//
// CG (pcg.h) on Morton-ordered centers with a shifted IC(0) preconditioner,
// the default above auto_ldlt_max_centers. Why this and not a direct solver:
// measured on the bunny at 40,000 centers, CHOLMOD supernodal with METIS
// needs 9.8 GFlop (1.5 s to order, 3.8 s to factor with the reference BLAS
// of this machine) and AMD 16 GFlop; IC(0) + CG at tolerance 1e-4 takes 28
// iterations and about 0.6 s CPU in all, and scales linearly (200,000 centers:
// 22 iterations). Assembly and the CG products use FitOptions::threads with
// bit-identical results for any thread count.
//
// Refusals instead of garbage: exact duplicates are detected during assembly
// (kInvalidArgument, naming both indices); a non-positive or tiny pivot, a CG
// that does not converge, or a large recomputed residual is kNumericalFailure.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/kernel.h"
#include "csrbf/limits.h"
#include "fit/solve/assemble.h"
#include "format/parallel_blocks.h"
#include "fit/solve/pcg.h"
#include "fit/solve/spatial_order.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using SpMat = CsrbfMatrix;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double RelativeResidualSym(const SpMat& lower_or_full, bool full, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& b, int threads) {
  Eigen::VectorXd ax(x.size());
  if (full) {
    MultiplySymmetric(lower_or_full, x.data(), ax.data(), threads);
  } else {
    ax = lower_or_full.selfadjointView<Eigen::Lower>() * x;
  }
  const double bn = b.norm();
  const double rn = (ax - b).norm();
  return bn > 0 ? rn / bn : rn;
}

Result<std::vector<double>> SolveCsrbfUnguarded(std::span<const Vec3> centers,
                                       std::span<const double> targets,
                                       const FitOptions& options, FitReport* report) {
  const auto t0 = Clock::now();
  const size_t m = centers.size();
  if (targets.size() != m) {
    return Status(ErrorCode::kInvalidArgument, "SolveCsrbf: " + std::to_string(m) +
                                                   " centers but " +
                                                   std::to_string(targets.size()) + " targets");
  }
  if (!KernelIsValid(options.kernel)) {
    return Status(ErrorCode::kInvalidArgument, "SolveCsrbf: unknown kernel");
  }
  if (!(std::isfinite(options.sigma) && options.sigma > 0)) {
    return Status(ErrorCode::kInvalidArgument, "SolveCsrbf: sigma must be finite and > 0");
  }
  if (m > 2 * static_cast<size_t>(kSpecMaxPoints)) {
    return Status(ErrorCode::kLimitExceeded, "SolveCsrbf: too many centers");
  }
  if (!options.initial_guess.empty() && options.initial_guess.size() != m) {
    return Status(ErrorCode::kInvalidArgument, "SolveCsrbf: initial_guess size differs");
  }
  for (size_t i = 0; i < m; ++i) {
    const Vec3& c = centers[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) ||
        !std::isfinite(targets[i])) {
      return Status(ErrorCode::kInvalidArgument,
                    "SolveCsrbf: center or target " + std::to_string(i) + " is not finite");
    }
  }
  FitReport local;
  FitReport& rep = report ? *report : local;
  rep = FitReport{};
  rep.centers = m;
  if (m == 0) {
    rep.solver = "none";
    return std::vector<double>{};
  }

  SolverKind kind = options.solver;
  if (kind == SolverKind::kAuto) {
    kind = m <= options.auto_ldlt_max_centers ? SolverKind::kLdlt
                                              : SolverKind::kCgIncompleteCholesky;
  }
  const bool full = kind != SolverKind::kLdlt;
  // CG works on spatially ordered centers (index k is center order[k]);
  // LDL^T orders by AMD itself.
  std::vector<uint32_t> order;
  std::vector<Vec3> ordered;
  if (full) {
    order = SpatialOrder(centers, options.sigma);
    ordered.resize(m);
    for (size_t k = 0; k < m; ++k) ordered[k] = centers[order[k]];
  }
  auto original = [&](size_t k) { return full ? order[k] : k; };
  SpMat a;
  const int threads = EffectiveThreads(options.threads, m);
  rep.threads = threads;
  CSRBF_RETURN_IF_ERROR(AssembleCsrbfMatrix(full ? std::span<const Vec3>(ordered) : centers,
                                            options.kernel, options.sigma, !full, &a,
                                            order, threads));
  rep.assembly_seconds = Since(t0);
  rep.nnz = full ? static_cast<size_t>(a.nonZeros())
                 : 2 * static_cast<size_t>(a.nonZeros()) - m;
  Eigen::VectorXd b(static_cast<Eigen::Index>(m));
  for (size_t k = 0; k < m; ++k) b[static_cast<Eigen::Index>(k)] = targets[original(k)];
  Eigen::VectorXd x;

  if (kind == SolverKind::kLdlt) {
    rep.solver = "ldlt-amd";
    Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    const auto tp = Clock::now();
    ldlt.compute(a);
    rep.factor_seconds = Since(tp);
    if (ldlt.info() != Eigen::Success) {
      return Status(ErrorCode::kNumericalFailure,
                    "SolveCsrbf: LDL^T factorization failed (Phi singular: near-coincident "
                    "centers?)");
    }
    const Eigen::VectorXd& d = ldlt.vectorD();
    const double dmin = d.minCoeff(), dmax = d.maxCoeff();
    rep.min_pivot = dmax > 0 ? dmin / dmax : 0;
    // Phi is SPD for distinct centers; a pivot this small means two centers
    // are so close that lambda would be noise.
    if (!(dmin > 1e-13 * dmax)) {
      return Status(ErrorCode::kNumericalFailure,
                    "SolveCsrbf: Phi is not numerically positive definite (smallest LDL^T "
                    "pivot / largest = " + Sci(rep.min_pivot) +
                        "): near-coincident centers or delta far below the point spacing");
    }
    x = ldlt.solve(b);
  } else {
    const int max_it = options.max_iterations > 0 ? options.max_iterations
                                                  : static_cast<int>(std::min<size_t>(10 * m, 1 << 30));
    x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
    if (!options.initial_guess.empty()) {
      for (size_t k = 0; k < m; ++k) {
        x[static_cast<Eigen::Index>(k)] = options.initial_guess[original(k)];
      }
    }
    const auto tp = Clock::now();
    JacobiPreconditioner* jacobi = nullptr;
    IncompleteCholeskyPreconditioner ic;
    std::unique_ptr<JacobiPreconditioner> jacobi_owner;
    if (kind == SolverKind::kCgJacobi) {
      rep.solver = "cg-jacobi";
      jacobi_owner = std::make_unique<JacobiPreconditioner>(a);
      jacobi = jacobi_owner.get();
    } else {
      rep.solver = "cg-ichol";
      // Shift 1e-2 of the scaled diagonal: on the bunny (20,000 points) IC(0)
      // breaks down unshifted and at 1e-3 .. 4e-3; 1e-2 factors at once and
      // needs 28 iterations (8e-3 after three breakdowns: 24; 3e-2: 45).
      CSRBF_RETURN_IF_ERROR(ic.Compute(a, 1e-2));
      rep.ic_shift = ic.shift();
    }
    rep.factor_seconds = Since(tp);
    const Preconditioner& pre = jacobi ? static_cast<const Preconditioner&>(*jacobi)
                                       : static_cast<const Preconditioner&>(ic);
    PcgStats st;
    const Status cg = SolvePcg(a, b, pre, options.tolerance, max_it, threads, &x, &st);
    rep.iterations = st.iterations;
    CSRBF_RETURN_IF_ERROR(cg);
  }

  rep.relative_residual = RelativeResidualSym(a, full, x, b, threads);
  const double allowed = std::max(options.tolerance * 100.0, 1e-8);
  if (!std::isfinite(rep.relative_residual) || rep.relative_residual > allowed) {
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbf: relative residual " + Sci(rep.relative_residual) +
                      " after the solve (allowed " + Sci(allowed) + "); Phi is ill-conditioned");
  }
  rep.seconds = Since(t0);
  std::vector<double> lambda(m);
  for (size_t k = 0; k < m; ++k) lambda[original(k)] = x[static_cast<Eigen::Index>(k)];
  return lambda;
}

}  // namespace

Result<std::vector<double>> SolveCsrbf(std::span<const Vec3> centers,
                                       std::span<const double> targets,
                                       const FitOptions& options, FitReport* report) {
  return GuardApi("SolveCsrbf", [&] { return SolveCsrbfUnguarded(centers, targets, options, report); });
}

}  // namespace csrbf
