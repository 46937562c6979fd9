// Runs at build time, compiled with the library's flags (fp_guard.cmake):
// checks that the compiler evaluates binary64 arithmetic as spec §1.2
// requires, for the rules that no predefined macro announces (fp_guard.h has
// the rest). Exits 1, naming the broken rule, when one fails.
//
// Each check computes, from volatile inputs the optimizer cannot see, an
// expression whose IEEE result differs from what the forbidden
// transformation gives, in the forms the library uses (a * b + c in dot
// products and kernels, sums of terms, division by constants).
#include <cmath>
#include <cstdio>

#include "format/fp_guard/fp_guard.h"

namespace {

volatile double v_one = 1.0;
volatile double v_eps = 0x1p-27;  // (1 + e)(1 - e) = 1 - 2^-54: rounds to 1
volatile double v_tiny = 0x1p-60;
volatile double v_five = 5.0;
volatile double v_big = 0x1p1023;
volatile double v_min = 0x1p-1022;  // the smallest normal binary64
volatile double v_zero = 0.0;

int failures = 0;

void Check(bool ok, const char* rule) {
  if (ok) return;
  std::fprintf(stderr,
               "csrbf: the compiler flags break bit-exact decoding (spec §1.2): %s.\n"
               "Build without -ffast-math, -funsafe-math-optimizations, -ffp-contract=fast "
               "(the project sets -ffp-contract=off -fno-fast-math; see DEVELOPERS.md, "
               "\"Floating-point guard\").\n",
               rule);
  ++failures;
}

}  // namespace

int main() {
  const double one = v_one, eps = v_eps, tiny = v_tiny;

  // Contraction: a * b + c fused into one FMA keeps the -2^-54 the
  // rounded product loses.
  const double a = one + eps, b = one - eps, c = -one;
  const double fused = a * b + c;
  Check(fused == 0.0,
        "a * b + c kept the unrounded product (contraction into a fused multiply-add, or extended "
        "precision)");
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += a * b + c;  // the loop form, vectorized or not
  Check(sum == 0.0,
        "a * b + c in a loop kept the unrounded product (contraction into a fused multiply-add, or "
        "extended precision)");

  // Reassociation: (1 + 2^-60) - 1 is 0 in binary64, 2^-60 reassociated.
  Check((one + tiny) - one == 0.0,
        "(x + y) - x did not round x + y (reassociation, or extended precision)");

  // Reciprocal: 5 / 3 rounds to 0x1.aaaaaaaaaaaabp+0, 5 * (1 / 3) to ...aaap+0.
  const double five = v_five;
  Check(five / 3.0 == 0x1.aaaaaaaaaaaabp+0,
        "x / 3 is not the rounded quotient (x * (1 / 3): reciprocal math, or extended precision)");

  // Excess precision: 2^1023 * 2 overflows binary64; x87 registers hold it.
  const double big = v_big;
  Check(std::isinf(big * 2.0 / 2.0),
        "2^1023 * 2 / 2 did not overflow (extended precision, e.g. x87, or reassociation)");

  // Non-finite values and signed zeros stay what IEEE 754 says.
  const double inf = big * 2.0;
  Check(std::isinf(inf) && !std::isfinite(inf - inf) && std::isnan(inf - inf),
        "std::isfinite / std::isnan were assumed true / false (finite-math-only)");
  Check(std::signbit(-v_zero + 0.0) == false && std::signbit(-v_zero) == true,
        "signed zeros were not preserved");

  // Subnormals: 2^-1022 / 4 is a subnormal, 0 under flush-to-zero.
  Check(v_min / 4.0 > 0.0, "subnormal results were flushed to zero");

  return failures == 0 ? 0 : 1;
}
