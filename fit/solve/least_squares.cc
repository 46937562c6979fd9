// Least-squares CSRBF coefficients over every input point (csrbf_fit.h).
//
// The system is the stacked sparse matrix A = [A_data; sqrt(w) Phi] with
// A_data[k][j] = phi(|x_k - c_j| / sigma), right-hand side [0; sqrt(w) d],
// solved by Eigen's LeastSquaresConjugateGradient (CG on the normal
// equations without forming A^T A, diagonal preconditioner from A's column
// norms), warm-started from the interpolating solution. A^T A would hold
// the center pairs within 2 sigma, about 8 times Phi's nonzeros; A itself
// is one kernel support per row.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "csrbf/csrbf_fit.h"
#include "csrbf/kernel.h"
#include "csrbf/limits.h"
#include "fit/neighbours/kd_tree.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using Clock = std::chrono::steady_clock;
using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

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

Result<std::vector<double>> SolveUnguarded(std::span<const Vec3> centers,
                                           std::span<const double> targets,
                                           std::span<const Vec3> data, const FitOptions& fit,
                                           const LeastSquaresOptions& ls,
                                           std::span<const double> initial, FitReport* report) {
  CSRBF_RETURN_IF_ERROR(Check(centers, targets, data, fit, ls, initial));
  const auto t0 = Clock::now();
  FitReport local;
  FitReport& rep = report ? *report : local;
  rep = FitReport{};
  rep.centers = centers.size();
  rep.solver = "least-squares-cg";
  if (centers.empty()) return std::vector<double>{};

  // Rows: the data points, then one row per center (its interpolation
  // constraint, weighted). Each row holds phi at the centers within sigma.
  const size_t m = centers.size();
  const size_t rows = data.size() + m;
  const double row_weight = std::sqrt(ls.center_weight);
  KdTree tree(centers);
  std::vector<Eigen::Triplet<double, int>> entries;
  std::vector<std::pair<uint32_t, double>> near;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(rows));
  auto add_row = [&](size_t row, const Vec3& x, double weight) {
    tree.Radius(x, fit.sigma * fit.sigma, &near);
    for (const auto& [j, d2] : near) {
      const double r = std::sqrt(d2) / fit.sigma;
      if (r < 1) entries.emplace_back(int(row), int(j), weight * KernelValue(fit.kernel, r));
    }
  };
  for (size_t k = 0; k < data.size(); ++k) add_row(k, data[k], 1.0);
  for (size_t j = 0; j < m; ++j) {
    add_row(data.size() + j, centers[j], row_weight);
    rhs[Eigen::Index(data.size() + j)] = row_weight * targets[j];
  }
  SpMat a{Eigen::Index(rows), Eigen::Index(m)};
  a.setFromTriplets(entries.begin(), entries.end());
  std::vector<Eigen::Triplet<double, int>>().swap(entries);
  rep.nnz = size_t(a.nonZeros());
  rep.assembly_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(Eigen::Index(m));
  for (size_t j = 0; j < initial.size(); ++j) x0[Eigen::Index(j)] = initial[j];
  Eigen::LeastSquaresConjugateGradient<SpMat> cg;
  cg.setTolerance(ls.tolerance);
  cg.setMaxIterations(ls.max_iterations);
  cg.compute(a);
  Eigen::VectorXd x = cg.solveWithGuess(rhs, x0);
  if (!x.allFinite())
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbfLeastSquares: the solve diverged (non-finite coefficients)");
  // The iteration stops at its count without converging fully: that is
  // the intended use (a few hundred steps from the interpolating fit), so
  // it is reported, not refused; a residual above the warm start's is.
  const double start = (a * x0 - rhs).norm();
  const double end = (a * x - rhs).norm();
  if (!initial.empty() && end > start)
    return Status(ErrorCode::kNumericalFailure,
                  "SolveCsrbfLeastSquares: the residual grew from the initial guess");
  const double norm_rhs = rhs.norm();
  rep.relative_residual = norm_rhs > 0 ? end / norm_rhs : end;
  rep.iterations = int(cg.iterations());
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return std::vector<double>(x.data(), x.data() + x.size());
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
