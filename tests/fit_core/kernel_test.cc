#include "csrbf/kernel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace csrbf {
namespace {

constexpr Kernel kAll[] = {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6};

TEST(KernelTest, PaperFormsAtSamplePoints) {
  for (double r : {0.0, 0.1, 0.37, 0.5, 0.9, 0.999}) {
    const double t = 1 - r;
    EXPECT_NEAR(KernelValue(Kernel::kC0, r), t * t, 1e-15);
    EXPECT_NEAR(KernelValue(Kernel::kC2, r), std::pow(t, 4) * (4 * r + 1), 1e-15);
    EXPECT_NEAR(KernelValue(Kernel::kC4, r), std::pow(t, 6) * (35 * r * r + 18 * r + 3), 1e-14);
    EXPECT_NEAR(KernelValue(Kernel::kC6, r),
                std::pow(t, 8) * (32 * r * r * r + 25 * r * r + 8 * r + 1), 1e-14);
  }
  EXPECT_EQ(KernelValue(Kernel::kC2, 0.0), 1.0);
  EXPECT_EQ(KernelValue(Kernel::kC4, 0.0), 3.0);
}

// spec §5.4 fixes the operation order (the COEF prediction of §10.12 needs
// phi bit for bit): each value equals the table's expression, one rounding
// per operation; the Horner forms differ in the last bit for some r, so a
// reordering fails here.
TEST(KernelTest, ValuesFollowTheSpecOperationOrder) {
  int horner_differs = 0;
  for (int i = 0; i < 4096; ++i) {
    const double r = i / 4096.0 + 1.0 / 3e5;
    const double a = 1.0 - r, a2 = a * a, a4 = a2 * a2;
    EXPECT_EQ(KernelValue(Kernel::kC0, r), a2);
    EXPECT_EQ(KernelValue(Kernel::kC2, r), a4 * ((4.0 * r) + 1.0));
    const double c4 = (a4 * a2) * ((((35.0 * r) * r) + (18.0 * r)) + 3.0);
    EXPECT_EQ(KernelValue(Kernel::kC4, r), c4);
    const double c6 = (a4 * a4) * ((((((32.0 * r) * r) * r) + ((25.0 * r) * r)) + (8.0 * r)) + 1.0);
    EXPECT_EQ(KernelValue(Kernel::kC6, r), c6);
    horner_differs += (a4 * a2) * ((35.0 * r + 18.0) * r + 3.0) != c4;
    horner_differs += (a4 * a4) * (((32.0 * r + 25.0) * r + 8.0) * r + 1.0) != c6;
  }
  EXPECT_GT(horner_differs, 0);
}

TEST(KernelTest, CompactSupport) {
  for (Kernel k : kAll) {
    for (double r : {1.0, 1.0000001, 2.0, 1e300}) {
      EXPECT_EQ(KernelValue(k, r), 0.0);
      EXPECT_EQ(KernelDerivative(k, r), 0.0);
      EXPECT_EQ(KernelPsi(k, r), 0.0);
      EXPECT_EQ(KernelSecondDerivative(k, r), 0.0);
    }
    EXPECT_LT(KernelValue(k, 1.0 - 1e-9), 1e-12);
    EXPECT_EQ(KernelValue(k, std::nan("")), 0.0);
  }
}

TEST(KernelTest, DerivativesMatchFiniteDifferences) {
  for (Kernel k : kAll) {
    for (double r = 0.05; r < 0.97; r += 0.0731) {
      const double h = 1e-6;
      const double fd1 = (KernelValue(k, r + h) - KernelValue(k, r - h)) / (2 * h);
      EXPECT_NEAR(KernelDerivative(k, r), fd1, 1e-6) << "kernel " << int(k) << " r " << r;
      EXPECT_NEAR(KernelPsi(k, r) * r, KernelDerivative(k, r), 1e-12);
      const double fd2 = (KernelDerivative(k, r + h) - KernelDerivative(k, r - h)) / (2 * h);
      EXPECT_NEAR(KernelSecondDerivative(k, r), fd2, 1e-5) << "kernel " << int(k) << " r " << r;
    }
  }
}

TEST(KernelTest, SmoothKernelsHaveFinitePsiAtZero) {
  EXPECT_EQ(KernelPsi(Kernel::kC2, 0.0), -20.0);
  EXPECT_EQ(KernelPsi(Kernel::kC4, 0.0), -56.0);
  EXPECT_EQ(KernelPsi(Kernel::kC6, 0.0), -22.0);
  EXPECT_EQ(KernelPsi(Kernel::kC0, 0.0), 0.0);  // documented subgradient
  // phi''(0) == psi(0) for the smooth ones (no radial term at the center).
  for (Kernel k : {Kernel::kC2, Kernel::kC4, Kernel::kC6}) {
    EXPECT_DOUBLE_EQ(KernelSecondDerivative(k, 0.0), KernelPsi(k, 0.0));
  }
}

}  // namespace
}  // namespace csrbf
