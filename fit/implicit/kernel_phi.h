// The one definition of the Wendland kernels phi, in the operation order of
// spec §5.4: KernelValue (evaluator, fitter), the COEF prediction (§10.12,
// bit-exact in every decoder) and the subsampler use it. Header-only so that
// their per-kernel loops inline it. Internal to the library.
#ifndef CSRBF_FIT_IMPLICIT_KERNEL_PHI_H_
#define CSRBF_FIT_IMPLICIT_KERNEL_PHI_H_

#include "csrbf/header.h"

namespace csrbf::kernel_internal {

// spec §5.4: phi(r) of kernel K for 0 <= r < 1 (the caller tests r < 1),
// with a = 1 - r, a2 = a * a, each operation in the order written there.
template <Kernel K>
inline double Phi(double r) {
  const double a = 1.0 - r;
  const double a2 = a * a;
  if constexpr (K == Kernel::kC0) {
    return a2;
  } else if constexpr (K == Kernel::kC2) {
    return (a2 * a2) * (4.0 * r + 1.0);
  } else if constexpr (K == Kernel::kC4) {
    return ((a2 * a2) * a2) * ((35.0 * r * r + 18.0 * r) + 3.0);
  } else {
    const double a4 = a2 * a2;
    return (a4 * a4) * (((32.0 * r * r * r + 25.0 * r * r) + 8.0 * r) + 1.0);
  }
}

// Phi<k>(r) for 0 <= r < 1; 0 for an enumerator outside the four.
inline double Phi(Kernel k, double r) {
  switch (k) {
    case Kernel::kC0: return Phi<Kernel::kC0>(r);
    case Kernel::kC2: return Phi<Kernel::kC2>(r);
    case Kernel::kC4: return Phi<Kernel::kC4>(r);
    case Kernel::kC6: return Phi<Kernel::kC6>(r);
  }
  return 0.0;
}

}  // namespace csrbf::kernel_internal

#endif  // CSRBF_FIT_IMPLICIT_KERNEL_PHI_H_
