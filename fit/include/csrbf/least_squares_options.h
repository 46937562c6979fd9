// The options of the least-squares fit (SolveCsrbfLeastSquares, csrbf_fit.h;
// EncodeOptions::least_squares), apart from the solver so that encoder.h
// needs only this.
#ifndef CSRBF_LEAST_SQUARES_OPTIONS_H_
#define CSRBF_LEAST_SQUARES_OPTIONS_H_

namespace csrbf {

struct LeastSquaresOptions {
  double center_weight = 1.0;
  int max_iterations = 300;
  double tolerance = 1e-7;  // on the normal equations' relative residual
};

}  // namespace csrbf

#endif  // CSRBF_LEAST_SQUARES_OPTIONS_H_
