// The options of the least-squares fit (SolveCsrbfLeastSquares, csrbf_fit.h;
// EncodeOptions::least_squares), apart from the solver so that encoder.h
// needs only this.
#ifndef CSRBF_LEAST_SQUARES_OPTIONS_H_
#define CSRBF_LEAST_SQUARES_OPTIONS_H_

namespace csrbf {

struct LeastSquaresOptions {
  // w of csrbf_fit.h: the weight of the interpolation rows (f at the surface
  // and off-surface centers) against the rows of the input points. 4 by
  // measurement of the exact reverse error (surface the decoder invents away
  // from the input; BENCHMARKS.md "Least-squares coefficients"): at 1 the
  // fit keeps f near 0 at the input points by letting it cross zero again
  // away from them (igea at 2,000 points: reverse PSNR 51.4 dB against the
  // interpolating fit's 61.3; bunny at 2,000 -0.75 dB, igea at 10,000
  // -1.07); at 4 no shared model loses more than 0.4 dB of it against the
  // interpolation (at 2, the bunny at 2,000 loses 0.52).
  // Each step up gives back forward error (igea at 2,000, exact forward:
  // 64.53 / 64.24 / 63.86 / 63.43 dB at 1 / 2 / 4 / 8; interpolation 61.09).
  double center_weight = 4.0;
  // 20 by measurement (exact forward error, 12-16 coefficient bits): 3 steps
  // reach most of the gain, 10 all but 0.02-0.6 dB, 20 within 0.05 dB of
  // 40 on bunny, igea and beetle-alt at 5,000 points and spot (BENCHMARKS.md
  // "Least-squares coefficients"); each step costs about one product with
  // the data rows and two with Phi.
  int max_iterations = 20;
  double tolerance = 1e-7;  // on the normal equations' relative residual
};

}  // namespace csrbf

#endif  // CSRBF_LEAST_SQUARES_OPTIONS_H_
