// spec §10: the COEF stream API, encoding half: the default coding, the
// choice of B for an error bound, and the mode dispatch.
#include <algorithm>
#include <cmath>
#include <string>

#include "codec/coef/encode/coef_encoders.h"
#include "csrbf/coefficient_coder.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {

CoefficientCoding DefaultCoefficientCoding(bool least_squares) {
  // Chosen by measurement: with the least-squares fit 14 bits cost at most
  // 0.07 dB against 16 (0.23 on spot) for 5.6-8.4% fewer bytes
  // (BENCHMARKS.md "Least-squares coefficients"); the interpolating fit
  // keeps 16 ("Normal bits with the interpolating default", "Defaults: least
  // squares, 14-bit coefficients, 4-bit normals").
  return CoefficientCoding{CoefficientMode::kLossyAdaptive, least_squares ? 14 : 16, 0};
}

int AdaptiveBitsForMaxError(std::span<const float> lambda, double max_error) {
  float m = 0;
  for (float x : lambda) {
    if (std::isfinite(x)) m = std::max(m, std::fabs(x));
  }
  if (m == 0) return kSpecMinCoefficientBits;
  int e = 0;
  std::frexp(m, &e);
  for (int b = kSpecMinCoefficientBits; b <= kSpecMaxCoefficientBits; ++b) {
    const int s = std::min(e - (b - 1), 128 - b);  // spec §10.8
    if (std::ldexp(1.0, s - 1) <= max_error) return b;
  }
  return kSpecMaxCoefficientBits;
}

namespace {

Result<Bytes> EncodeCoefficientsUnguarded(const CoefficientCoding& c, std::span<const float> lambda,
                                          const CoefficientGeometry& geometry,
                                          std::vector<float>* decoded, uint64_t* prediction_pairs) {
  CSRBF_RETURN_IF_ERROR(ValidateCoefficientCoding(c));
  if (lambda.size() % 2 != 0) {
    return Status(ErrorCode::kInvalidArgument,
                  "COEF: the coefficient array must hold 2N values, got " +
                      std::to_string(lambda.size()));
  }
  if (lambda.size() / 2 > kSpecMaxPoints) {
    return Status(ErrorCode::kInvalidArgument, "COEF: more than 2^24 points");
  }
  for (size_t i = 0; i < lambda.size(); ++i) {
    if (!std::isfinite(lambda[i])) {
      return Status(ErrorCode::kInvalidArgument,
                    "COEF: coefficient " + std::to_string(i) + " is " +
                        (std::isnan(lambda[i]) ? "NaN" : "infinite") +
                        "; only finite values can be coded");
    }
  }
  Bytes out;
  switch (c.mode) {
    case CoefficientMode::kLosslessPpm:
      out = EncodePpmFloats(lambda, c.ppm_order, geometry, c.prediction_iterations);
      break;
    case CoefficientMode::kLosslessZstd: {
      CSRBF_ASSIGN_OR_RETURN(out, EncodeShuffleZstd(lambda));
      break;
    }
    case CoefficientMode::kLossyUniform:
      out = EncodeLossyUniform(lambda, c.bits, decoded);
      break;
    case CoefficientMode::kLossyAdaptive:
      out = EncodeLossyAdaptive(lambda, c.bits, decoded);
      break;
    case CoefficientMode::kPredicted: {
      CSRBF_ASSIGN_OR_RETURN(out, EncodePredictedMode(uint32_t(lambda.size() / 2),
                                                      c.prediction_iterations, geometry, decoded,
                                                      prediction_pairs));
      break;
    }
  }
  if (decoded && (c.mode == CoefficientMode::kLosslessPpm ||
                  c.mode == CoefficientMode::kLosslessZstd)) {
    decoded->assign(lambda.begin(), lambda.end());
  }
  // spec §3.4: at least ceil(N/8) bytes; every mode accepts zero padding.
  const size_t n = lambda.size() / 2;
  if (out.size() < (n + 7) / 8) out.resize((n + 7) / 8, 0);
  return out;
}

}  // namespace

Result<Bytes> EncodeCoefficients(const CoefficientCoding& c, std::span<const float> lambda,
                                 const CoefficientGeometry& geometry, std::vector<float>* decoded,
                                 uint64_t* prediction_pairs) {
  return GuardApi("EncodeCoefficients", [&] {
    return EncodeCoefficientsUnguarded(c, lambda, geometry, decoded, prediction_pairs);
  });
}

}  // namespace csrbf
