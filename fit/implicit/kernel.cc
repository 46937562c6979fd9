// Wendland kernels (spec §5.4): phi comes from the one definition in
// kernel_phi.h; the derivative pieces below serve only the evaluator's
// gradient and curvature, which the spec leaves to rounding (§5.5).
#include "csrbf/kernel.h"

#include "fit/implicit/kernel_phi.h"

namespace csrbf {

double KernelValue(Kernel k, double r) { return r < 1.0 ? kernel_internal::Phi(k, r) : 0.0; }

double KernelPsi(Kernel k, double r) {
  if (!(r < 1.0)) return 0.0;
  const double t = 1.0 - r;
  const double t2 = t * t;
  switch (k) {
    case Kernel::kC0:
      // psi = -2 (1 - r) / r diverges at the cone point; the gradient there is
      // the symmetric subgradient 0 (see kernel.h).
      return r > 0.0 ? -2.0 * t / r : 0.0;
    case Kernel::kC2:
      return -20.0 * (t2 * t);
    case Kernel::kC4: {
      const double t5 = t2 * t2 * t;
      return -56.0 * t5 * (5.0 * r + 1.0);
    }
    case Kernel::kC6: {
      const double t7 = t2 * t2 * t2 * t;
      return -22.0 * t7 * ((16.0 * r + 7.0) * r + 1.0);
    }
  }
  return 0.0;
}

double KernelDerivative(Kernel k, double r) {
  if (!(r < 1.0)) return 0.0;
  if (k == Kernel::kC0) return -2.0 * (1.0 - r);
  return KernelPsi(k, r) * r;
}

double KernelSecondDerivative(Kernel k, double r) {
  if (!(r < 1.0)) return 0.0;
  const double t = 1.0 - r;
  const double t2 = t * t;
  switch (k) {
    case Kernel::kC0:
      return 2.0;
    case Kernel::kC2:
      return -20.0 * t2 * (1.0 - 4.0 * r);
    case Kernel::kC4:
      return 56.0 * (t2 * t2) * ((35.0 * r - 4.0) * r - 1.0);
    case Kernel::kC6: {
      const double t6 = t2 * t2 * t2;
      return 22.0 * t6 * (((160.0 * r + 15.0) * r - 6.0) * r - 1.0);
    }
  }
  return 0.0;
}

void KernelValueAndPsi(Kernel k, double r, double* value, double* psi) {
  *value = KernelValue(k, r);
  *psi = KernelPsi(k, r);
}

}  // namespace csrbf
