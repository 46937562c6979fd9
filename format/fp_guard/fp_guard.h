/*
 * The build refuses floating-point settings that would break bit-exact
 * decoding (spec §1.2: every operation one IEEE 754 binary64 operation,
 * rounded to nearest; no fused multiply-add, no extended precision, no
 * reassociation, no flush-to-zero).
 *
 * The build force-includes this header into every translation unit of the
 * library's modules (csrbf_add_module in CMakeLists.txt), so each one is
 * checked with the flags it is really compiled with. It catches what the
 * compiler announces through predefined macros:
 *   - -ffast-math, -Ofast (__FAST_MATH__);
 *   - its parts GCC announces: -ffinite-math-only (which also turns the
 *     decoder's std::isfinite checks of hostile input into "true"),
 *     -fassociative-math, -freciprocal-math, -fno-signed-zeros;
 *   - excess precision: FLT_EVAL_METHOD != 0, e.g. x87 arithmetic (32-bit
 *     x86 without -msse2 -mfpmath=sse, or -mfpmath=387).
 * What no macro announces, FP contraction (-ffp-contract=fast with FMA
 * instructions available; GCC's default outside strict ISO mode), and
 * Clang's -funsafe-math-optimizations parts, are caught by running a probe
 * built with the same flags before the modules compile (fp_probe.cc,
 * fp_guard.cmake). Both checks and their limits: DEVELOPERS.md,
 * "Floating-point guard".
 *
 * C and C++; no declarations, only checks.
 */
#ifndef CSRBF_FORMAT_FP_GUARD_FP_GUARD_H_
#define CSRBF_FORMAT_FP_GUARD_FP_GUARD_H_

#include <float.h>

#if defined(__FAST_MATH__)
#error "csrbf: -ffast-math (or -Ofast) breaks bit-exact decoding (spec §1.2)"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "csrbf: -ffinite-math-only breaks the decoder's checks of non-finite input"
#endif
#if defined(__ASSOCIATIVE_MATH__) || defined(__RECIPROCAL_MATH__) || defined(__NO_SIGNED_ZEROS__)
#error "csrbf: -funsafe-math-optimizations or a part of it breaks bit-exact decoding (§1.2)"
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "csrbf: excess precision (FLT_EVAL_METHOD != 0: x87) breaks §1.2; use -msse2 -mfpmath=sse"
#endif

#endif  // CSRBF_FORMAT_FP_GUARD_FP_GUARD_H_
