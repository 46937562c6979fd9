// Internal: assembly of the CSRBF matrix Phi_ij = phi(|c_i - c_j| / sigma)
// in compressed-column form straight from a uniform grid (no triplets, no
// sort of the whole matrix): the slow part of a kd-tree + setFromTriplets
// assembly was the triplet sort, not the search.
#ifndef CSRBF_FIT_SOLVE_ASSEMBLE_H_
#define CSRBF_FIT_SOLVE_ASSEMBLE_H_

#include <Eigen/SparseCore>

#include <span>

#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

using CsrbfMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Distinct centers nearer than this times sigma are refused (assemble.cc).
inline constexpr double kNearCenterRatio = 1e-7;

// lower_only: column j holds rows i >= j (what SimplicialLDLT<Lower> reads);
// otherwise every row. kInvalidArgument naming both indices when two centers
// coincide exactly, kNumericalFailure naming both when they are nearer than
// kNearCenterRatio * sigma; `names` (empty, or one per center) maps an index to the
// number the message uses (the caller's index before a reordering).
// Columns are built in parallel on `threads` threads (0 = hardware
// concurrency); the matrix is bit-identical for any thread count.
Status AssembleCsrbfMatrix(std::span<const Vec3> centers, Kernel kernel, double sigma,
                           bool lower_only, CsrbfMatrix* out,
                           std::span<const uint32_t> names = {}, int threads = 1);

}  // namespace csrbf

#endif  // CSRBF_FIT_SOLVE_ASSEMBLE_H_
