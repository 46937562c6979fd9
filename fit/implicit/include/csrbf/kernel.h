// Wendland compactly supported radial basis functions (paper §3.1, eq. 4;
// spec §5.4) and the derivative pieces the evaluator needs.
//
// Each kernel is a function of the scaled distance r = |x - c| / sigma, r >= 0,
// and is exactly zero for r >= 1 (compact support):
//
//   C0  phi(r) = (1-r)^2
//   C2  phi(r) = (1-r)^4 (4r + 1)
//   C4  phi(r) = (1-r)^6 (35r^2 + 18r + 3)
//   C6  phi(r) = (1-r)^8 (32r^3 + 25r^2 + 8r + 1)
//
// These are the paper's forms (not normalized: phi(0) is 1, 1, 3, 1).
// KernelValue is plain IEEE-754 binary64 with no FMA (the build uses
// -ffp-contract=off), in the operation order spec §5.4 fixes, so that it
// gives the same bits on every platform; the derivatives are exact up to
// rounding.
//
// Derivatives (algorithms.md §5.2), with psi(r) = phi'(r) / r:
//   grad_x phi(|x-c|/sigma) = psi(r) (x - c) / sigma^2
//   Hess_x phi(|x-c|/sigma) = (1/sigma^2) [ psi(r) I + (phi''(r) - psi(r)) u u^T ],
//   u = (x - c) / |x - c|  (the second term vanishes at r = 0 for C2..C6).
//
// C0 is not differentiable at r = 0 (a cone point): KernelPsi returns 0 there
// (the symmetric subgradient) and KernelSecondDerivative is 2 everywhere
// inside the support; Taubin distances at the centers are then meaningless,
// which is one reason the paper and our default use C2.
//
// All functions are pure and thread-safe. r is a distance (r >= 0); a negative
// or NaN r is a precondition violation (the result is then unspecified but
// finite-or-NaN, never a crash). An enumerator outside the four returns 0.
#ifndef CSRBF_KERNEL_H_
#define CSRBF_KERNEL_H_

#include "csrbf/header.h"

namespace csrbf {

// phi(r); 0 for r >= 1.
double KernelValue(Kernel k, double r);

// phi'(r); 0 for r >= 1.
double KernelDerivative(Kernel k, double r);

// psi(r) = phi'(r) / r, finite at r = 0 for C2, C4, C6 (C0: see above); 0 for
// r >= 1.
double KernelPsi(Kernel k, double r);

// phi''(r); 0 for r >= 1.
double KernelSecondDerivative(Kernel k, double r);

// Value and psi together (the evaluator's hot path); 0, 0 for r >= 1.
void KernelValueAndPsi(Kernel k, double r, double* value, double* psi);

// True for kernels with a continuous gradient at r = 0 (C2, C4, C6).
inline bool KernelIsSmooth(Kernel k) { return k != Kernel::kC0; }

// True when `k` is one of the four defined enumerators.
inline bool KernelIsValid(Kernel k) {
  return k == Kernel::kC0 || k == Kernel::kC2 || k == Kernel::kC4 || k == Kernel::kC6;
}

}  // namespace csrbf

#endif  // CSRBF_KERNEL_H_
