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
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

enum class SolverKind : uint8_t {
  kAuto = 0,         // LDL^T up to auto_ldlt_max_centers, else CG + incomplete Cholesky
  kLdlt = 1,         // Eigen SimplicialLDLT, AMD ordering (direct; exact up to rounding)
  kCgIncompleteCholesky = 2,  // CG + Eigen IncompleteCholesky (IC(0)) on Morton-ordered centers
  kCgJacobi = 3,     // CG with a diagonal preconditioner (cheapest setup)
};

struct FitOptions {
  Kernel kernel = Kernel::kC2;
  double sigma = 0;              // support radius, in the centers' units; > 0
  SolverKind solver = SolverKind::kAuto;
  // CG stops at |Phi lambda - d| <= tolerance * |d|. Any solve is refused
  // (kNumericalFailure) when its recomputed relative residual exceeds
  // max(100 * tolerance, 1e-8).
  // 1e-8 is far below what matters: on the bunny (20,000 centers) PSNR is
  // identical to 0.01 dB from 1e-5 to 1e-10, since lambda is rounded to
  // float32 anyway.
  double tolerance = 1e-8;
  int max_iterations = 0;        // CG; 0 = 10 * M
  // Above this many centers kAuto uses CG + incomplete Cholesky: on the
  // bunny CG-IC already beats LDL^T at 10,000 centers (fit report figures).
  size_t auto_ldlt_max_centers = 6000;
  // Optional CG starting point (a warm start, e.g. from a coarser level's
  // solution mapped onto these centers); empty or one value per center.
  std::span<const double> initial_guess = {};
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
  std::string solver;            // "ldlt-amd", "cg-ichol", "cg-jacobi"
};

// Returns lambda, one per center.
// kInvalidArgument: sizes differ, sigma not finite/positive, non-finite
//   input, an unknown kernel, or two coincident centers (named by index:
//   deduplicate first; coincident centers make Phi singular).
// kNumericalFailure: the factorization found a non-positive pivot (Phi not
//   SPD, e.g. near-duplicate centers), CG did not converge, or the residual
//   is not small; the message gives the figure. Never returns garbage.
// `report` may be null.
Result<std::vector<double>> SolveCsrbf(std::span<const Vec3> centers,
                                       std::span<const double> targets,
                                       const FitOptions& options, FitReport* report);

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

// Indices of the first occurrence of each distinct position (exact binary64
// equality), in increasing order. Coincident centers make Phi singular; run
// this before fitting.
std::vector<uint32_t> UniquePointIndices(std::span<const Vec3> positions);

}  // namespace csrbf

#endif  // CSRBF_CSRBF_FIT_H_
