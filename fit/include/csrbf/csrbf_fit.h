// The CSRBF fit (paper §3, eq. 2-4): solve Phi lambda = d for the
// coefficients of f(x) = sum_j lambda_j phi(|x - c_j| / sigma), with
// Phi_ij = phi(|c_i - c_j| / sigma). Encoder side (module csrbf_fit_solve).
//
// Phi is sparse (compact support), symmetric and, for distinct centers,
// positive definite for all four Wendland kernels in R^3 (algorithms.md §5.1),
// so it is solved by sparse Cholesky (LDL^T, AMD ordering) or preconditioned
// conjugate gradients, in binary64. The caller rounds lambda to float32 for
// the file (spec §5) and should re-measure quality after that rounding.
//
// Fit on the decoded geometry: pass the centers exactly as the decoder rebuilds
// them (BuildCenters in offsurface.h over dequantized positions and decoded
// normals), so the decoded function is the encoder's function.
//
// All functions are thread-compatible (no shared state); they may run
// concurrently on different inputs.
#ifndef CSRBF_CSRBF_FIT_H_
#define CSRBF_CSRBF_FIT_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/header.h"
#include "csrbf/least_squares_options.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

enum class SolverKind : uint8_t {
  kAuto = 0,         // LDL^T up to auto_ldlt_max_centers, else CG + incomplete Cholesky
  kLdlt = 1,         // Eigen SimplicialLDLT, AMD ordering (direct; exact up to rounding)
  kCgIncompleteCholesky = 2,  // CG + shifted IC(0), float32 factor, Morton-ordered centers
  kCgJacobi = 3,     // CG with a diagonal preconditioner (cheapest setup)
};

struct FitOptions {
  Kernel kernel = Kernel::kC2;
  double sigma = 0;              // support radius, in the centers' units; > 0
  SolverKind solver = SolverKind::kAuto;
  // CG stops at |Phi lambda - d| <= tolerance * |d|. Any solve is refused
  // (kNumericalFailure) when its recomputed relative residual exceeds
  // max(100 * tolerance, 1e-8).
  // Default 1e-4, chosen by measurement (bunny, uniform random subsets,
  // C2, float32 lambda): PSNR equal to 0.01 dB to a 1e-8 solve at 5,000
  // points (68.97 dB; 52 vs 126 iterations) and 20,000 points (81.87 dB; 58
  // vs 227 iterations); 3e-4 loses 0.01 dB, 1e-3 0.04 dB at 20,000. LDL^T
  // solves are exact regardless.
  double tolerance = 1e-4;
  int max_iterations = 0;        // CG; 0 = 10 * M
  // Above this many centers kAuto uses CG + incomplete Cholesky: on the
  // bunny (uniform random subsets) CG at the default tolerance is 4x to 6x
  // faster than LDL^T from 2,000 to 6,000 centers with the same PSNR to
  // 0.01 dB (56.25, 61.37, 64.67 dB at 1,000, 2,000, 3,000 points).
  size_t auto_ldlt_max_centers = 1000;
  // Optional CG starting point (a warm start, e.g. from a coarser level's
  // solution mapped onto these centers); empty or one value per center.
  std::span<const double> initial_guess = {};
  // Threads for assembly and the CG matrix products (0 = hardware
  // concurrency). lambda is bit-identical for any value: work is split by
  // fixed row blocks and every sum keeps its order.
  int threads = 0;
};

struct FitReport {
  size_t centers = 0;
  size_t nnz = 0;                // stored nonzeros of the full symmetric Phi
  double relative_residual = 0;  // |Phi lambda - d| / |d| (recomputed after the solve)
  double seconds = 0;            // assembly + solve, wall clock
  double assembly_seconds = 0;
  double factor_seconds = 0;     // LDL^T factorization or preconditioner setup
  int iterations = 0;            // CG iterations; 0 for direct solves
  double min_pivot = 0;          // LDL^T: smallest D_ii / largest D_ii; 0 for CG
  double ic_shift = 0;           // cg-ichol: diagonal shift the IC(0) factor needed
  int threads = 1;               // threads used (the result does not depend on it)
  std::string solver;            // "ldlt-amd", "cg-ichol", "cg-jacobi"
};

// Returns lambda, one per center.
// kInvalidArgument: sizes differ, sigma not finite/positive, non-finite
//   input, an unknown kernel, or two coincident centers (named by index:
//   deduplicate first; coincident centers make Phi singular).
// kNumericalFailure: two centers nearer than 1e-7 sigma (named by index:
//   Phi is numerically singular), the factorization found a non-positive
//   pivot (Phi not SPD), CG broke down or did not converge, or the residual
//   is not small; the message gives the figure. Never returns garbage.
// `report` may be null.
Result<std::vector<double>> SolveCsrbf(std::span<const Vec3> centers,
                                       std::span<const double> targets,
                                       const FitOptions& options, FitReport* report);

// Least-squares coefficients for the same centers: minimize over lambda
//
//   sum_k f(x_k)^2  +  w * sum_j (f(c_j) - d_j)^2,   w = center_weight,
//
// with x_k the data points (the encoder passes every input point) and
// (c_j, d_j) the interpolation constraints SolveCsrbf satisfies exactly
// (surface centers with 0, off-surface centers with their distance). So the
// zero set follows all of the input, not only the kept points, while the
// off-surface constraints keep f a signed distance near the surface;
// w -> infinity gives SolveCsrbf's interpolation back. The file stores
// lambda either way (spec §10, modes 0-3); what it loses is that f is no
// longer exactly 0 at the surface centers.
//
// Solved by CG on the normal equations (A^T A never formed) with the
// preconditioner (M M)^-1, M the incomplete Cholesky factor of Phi: in the
// values of f at the centers the system is well conditioned, so a few steps
// reach nearly the least-squares optimum (BENCHMARKS.md "Least-squares
// coefficients": 10 steps from the interpolating fit). From `initial`
// (SolveCsrbf's solution, or empty for zero), for at most max_iterations
// steps; stopping there short of the tolerance is the normal case, not an
// error. Memory: the data rows by rows and by columns, 24 bytes per
// (data point, center within sigma) pair (28 while they are built), plus
// Phi and its factor. The products run on FitOptions::threads threads
// (0 = hardware concurrency); lambda is bit-identical for any thread count.
// kInvalidArgument: sizes differ, a non-finite value, sigma, center_weight,
//   tolerance or max_iterations out of range, an unknown kernel, two
//   centers that coincide (as SolveCsrbf).
// kNumericalFailure: the iteration diverged, or ended with a larger
//   residual than `initial` had, or two centers nearly coincide.
Result<std::vector<double>> SolveCsrbfLeastSquares(std::span<const Vec3> centers,
                                                   std::span<const double> targets,
                                                   std::span<const Vec3> data,
                                                   const FitOptions& fit,
                                                   const LeastSquaresOptions& least_squares,
                                                   std::span<const double> initial,
                                                   FitReport* report);

// Off-surface distance rule (encoder side; spec §5.3 stores the result in
// the header): delta0 = min(0.5 * mean nearest-neighbour distance of the
// surface points, 0.5 * sigma). Needs >= 2 distinct points; returns 0.5*sigma
// for fewer. Units are the points'.
double DefaultDelta(std::span<const Vec3> positions, double sigma);

// Mean distance from each point to its nearest other point (0 for < 2 points).
double MeanNearestNeighborDistance(std::span<const Vec3> positions);

// Mean distance from each point to its k-th nearest other point.
double MeanKthNeighborDistance(std::span<const Vec3> positions, int k);

// Carr's check on the DECODED positions and normals: for each point i, h_i is
// the smallest h in 0..3 such that no other surface point is strictly nearer
// to p_i + delta 2^-h n_i than p_i is (3 when none passes). The result goes in
// the OFFS stream when the header's rule is kHalvings.
std::vector<uint8_t> ChooseHalvings(std::span<const Vec3> positions,
                                    std::span<const Vec3> normals, double delta);

}  // namespace csrbf

#endif  // CSRBF_CSRBF_FIT_H_
