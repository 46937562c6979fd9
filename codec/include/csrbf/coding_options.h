// How the coefficients are coded (spec §10.2): the choice EncodeOptions and
// EncodeReport carry, apart from the COEF coders themselves
// (coefficient_coder.h, internal), so that encoder.h needs only this.
#ifndef CSRBF_CODING_OPTIONS_H_
#define CSRBF_CODING_OPTIONS_H_

#include "csrbf/header.h"

namespace csrbf {

// The header fields that govern the COEF stream (spec §4.1), and one
// encoder-only choice of the lossless mode.
struct CoefficientCoding {
  CoefficientMode mode = CoefficientMode::kLosslessPpm;
  int bits = 0;       // B: 2..24 in the lossy modes, 0 otherwise
  int ppm_order = 0;  // k: 0..8 in kLosslessPpm, 0 otherwise (kLossyAdaptive uses
                      // the fixed order of spec §10.8)
  // Encoder only, kLosslessPpm (stored in the payload, not the header, spec
  // §10.3.1): iterations of the decoder-side prediction, 0..32, or -1 for
  // kDefaultPredictionIterations. More iterations give fewer bits and cost
  // decode time (each is about two passes over the ~80 neighbours per center
  // of a beta = 2 fit); 0 decodes fastest. The encoder still writes K = 0
  // when the geometry is incomplete or prediction does not make the payload
  // smaller. kPredicted: the K of the payload, 1..32, or -1 for
  // kDefaultPredictedModeIterations. Ignored by the decoder and the other
  // modes.
  int prediction_iterations = -1;
  friend bool operator==(const CoefficientCoding&, const CoefficientCoding&) = default;
};

// Chosen by measurement of rate against decode time: BENCHMARKS.md,
// "Measurements behind the format", Coefficient modes.
inline constexpr int kDefaultPredictionIterations = 16;
// kPredicted's iteration count when none is given, chosen by measurement on
// every shared model (BENCHMARKS.md "Predicted coefficients").
inline constexpr int kDefaultPredictedModeIterations = 16;

// EncodeOptions::coefficients may leave B of kLossyAdaptive at this value:
// the encoder then codes at DefaultCoefficientCoding(least squares) for the
// fit it makes (EncodeReport::coefficients says what was written). The
// default of EncodeOptions, {kLossyAdaptive, kCoefficientBitsByFit}.
inline constexpr int kCoefficientBitsByFit = 0;
inline constexpr CoefficientCoding kDefaultEncoderCoefficients{CoefficientMode::kLossyAdaptive,
                                                               kCoefficientBitsByFit, 0};

// The library default for a fit, chosen by measurement: lossy-adaptive at
// B = 14 for least-squares coefficients, B = 16 for interpolating ones
// (whose coefficients carry the detail between the kept points: at B = 14 the
// files of every point lose up to 9 dB, subsets up to 2.3 dB). BENCHMARKS.md
// "Defaults: least squares, 14-bit coefficients, 4-bit normals".
CoefficientCoding DefaultCoefficientCoding(bool least_squares);

// What the encoder writes instead of kPredicted when the prediction would
// exceed the mode's pair budget (spec §10.13): the fitted coefficients, mode 3
// at B = 16 (BENCHMARKS.md "Predicted coefficients"). The predicted mode
// implies the interpolating fit, whose coefficients lose up to 2.3 dB at the
// default's B = 14 (BENCHMARKS.md "Normal bits with the interpolating
// default"), so 16.
inline constexpr CoefficientCoding kPredictedModeFallback{CoefficientMode::kLossyAdaptive, 16, 0};

}  // namespace csrbf

#endif  // CSRBF_CODING_OPTIONS_H_
