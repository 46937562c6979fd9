// spec §10.12: the decoder-side prediction of the lossless mode. Internal to
// csrbf_coef.
//
// The decoder knows every center and every target of the fit before COEF
// (spec §5.3), so it can run a few iterations of a solve of Phi lambda = d
// itself; the coder then codes each coefficient as the difference between
// its bits and the prediction's bits (spec §10.3.3). Every floating-point
// operation here is binary64, in the order spec §10.12 lists, without FMA
// (-ffp-contract=off), so an independent decoder reproduces the prediction
// bit for bit; only the neighbour search (a sorted grid) is free.
#ifndef CSRBF_CODEC_COEF_COEF_PREDICTION_H_
#define CSRBF_CODEC_COEF_COEF_PREDICTION_H_

#include <cstdint>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "csrbf/status.h"

namespace csrbf {

// spec §10.12.4: the prediction may use at most this many neighbour pairs per
// payload byte, which bounds its memory (12 bytes per pair) and work, and a
// predicted payload holds at least one byte per 4 coefficients (~220 bytes
// of working memory each): together < 1,500 bytes per payload byte, below
// the 2048 of §11.3.
inline constexpr uint64_t kPredictionPairsPerByte = 48;
inline constexpr uint64_t kPredictionCoefficientsPerByte = 4;
// spec §10.2: the largest iteration count a stream may ask for.
inline constexpr int kMaxPredictionIterations = 32;
// spec §10.13: a mode-4 stream may use at most this many pairs per
// coefficient (2N coefficients), so its work and memory are paid by the
// point count, which POSN pays for (spec §3.4, §11.3).
inline constexpr uint64_t kPredictedModePairsPerCoefficient = 96;

// The 2N predicted binary32 values in **interleaved order** (spec §10.1):
// `iterations` (1..kMaxPredictionIterations) iterations of the
// conjugate gradient of spec §10.12.3 (preconditioned by block symmetric SOR
// over the {center, partner} pairs) from lambda = 0.
// Preconditions: g.complete(n). Errors: kLimitExceeded when the neighbour
// pairs exceed `max_pairs` (checked while they are found, before they are
// all stored). `pairs` (may be null) receives the number of pairs.
// `dense_grid` = false forces the sorted-array neighbour search that sparse
// sets use; it finds the same pairs (tests compare the two).
// `candidate_tests` (may be null) receives the candidates the pair search
// tested, also when it fails: at most 64 x (max_pairs + 2N) plus one grid
// row (spec §10.12.4), whatever the geometry.
Result<std::vector<float>> PredictCoefficients(const CoefficientGeometry& g, uint32_t n,
                                               int iterations, uint64_t max_pairs,
                                               uint64_t* pairs = nullptr, bool dense_grid = true,
                                               uint64_t* candidate_tests = nullptr);

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_COEF_PREDICTION_H_
