// The options of the least-squares fit (SolveCsrbfLeastSquares, csrbf_fit.h;
// EncodeOptions::least_squares), apart from the solver so that encoder.h
// needs only this.
#ifndef CSRBF_LEAST_SQUARES_OPTIONS_H_
#define CSRBF_LEAST_SQUARES_OPTIONS_H_

namespace csrbf {

struct LeastSquaresOptions {
  double center_weight = 1.0;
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
