// phi_C2(r) for r < 1, else 0: the kernel of spec §5.4 from its one
// definition (kernel_phi.h), inlined: the subsampler evaluates it once per
// neighbour pair at the start and once per live neighbour of each removal.
// Internal to csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_WENDLAND_C2_H_
#define CSRBF_FIT_SUBSAMPLE_WENDLAND_C2_H_

#include <bit>
#include <cstdint>

#include "fit/implicit/kernel_phi.h"

namespace csrbf::subsample_internal {

inline double PhiC2(double r) {
  return r < 1.0 ? kernel_internal::Phi<Kernel::kC2>(r) : 0.0;
}

// The subsampler's fixed-point phi (subsample.h, "Arithmetic"): PhiC2(r) in
// units of 2^-frac_bits, rounded to nearest (halves up), in [0, 2^frac_bits].
// `scale` = 2^frac_bits exactly (so the product is exact, and the only
// rounding is that of +0.5 and the truncation). One definition for the
// initial sums and every removal, so a removal subtracts exactly the term
// that was added.
inline int64_t PhiFixed(double r, double scale) {
  return static_cast<int64_t>(PhiC2(r) * scale + 0.5);
}

// frac_bits for n points: every S_i is at most n * 2^frac_bits < 2^62
// (each term <= 2^frac_bits, N_i <= n), so no sum can overflow int64.
// 46 bits on the bunny, 30 at 2^32 points.
inline int FixedFracBits(uint64_t n) { return 62 - std::bit_width(n); }

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_WENDLAND_C2_H_
