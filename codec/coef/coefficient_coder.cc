// spec §10: the COEF stream API, mode dispatch and the checks every mode shares.
#include "csrbf/coefficient_coder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {

CoefficientCoding DefaultCoefficientCoding() {
  // Chosen by measurement (README "Coefficients", coef_bench, spec §10.2):
  // on the bunny at N = 2,000 / 5,000 / 10,000, B = 16 costs at most 0.003 dB
  // of PSNR for 11.1-11.5 bits per coefficient, against 24.9-25.9 lossless.
  return CoefficientCoding{CoefficientMode::kLossyAdaptive, 16, 0};
}

// spec §10.2: which (mode, B, k) combinations exist.
Status ValidateCoefficientCoding(const CoefficientCoding& c, ErrorCode code) {
  switch (c.mode) {
    case CoefficientMode::kLosslessPpm:
      if (c.bits != 0) return Status(code, "COEF: coefficient_bits must be 0 in lossless modes");
      if (c.ppm_order < 0 || c.ppm_order > kSpecMaxPpmOrder) {
        return Status(code, "COEF: ppm_order " + std::to_string(c.ppm_order) + " outside 0..8");
      }
      if (c.prediction_iterations < -1 || c.prediction_iterations > kMaxPredictionIterations) {
        return Status(code, "COEF: prediction_iterations " +
                                std::to_string(c.prediction_iterations) + " outside -1..32");
      }
      return Status::Ok();
    case CoefficientMode::kLosslessZstd:
      if (c.bits != 0) return Status(code, "COEF: coefficient_bits must be 0 in lossless modes");
      if (c.ppm_order != 0) return Status(code, "COEF: ppm_order must be 0 outside lossless-ppm");
      return Status::Ok();
    case CoefficientMode::kPredicted:
      if (c.bits != 0) return Status(code, "COEF: coefficient_bits must be 0 in the predicted mode");
      if (c.ppm_order != 0) return Status(code, "COEF: ppm_order must be 0 outside lossless-ppm");
      if (c.prediction_iterations == 0 || c.prediction_iterations < -1 ||
          c.prediction_iterations > kMaxPredictionIterations) {
        return Status(code, "COEF: prediction_iterations " +
                                std::to_string(c.prediction_iterations) +
                                " outside 1..32 in the predicted mode");
      }
      return Status::Ok();
    case CoefficientMode::kLossyUniform:
    case CoefficientMode::kLossyAdaptive:
      if (c.bits < kSpecMinCoefficientBits || c.bits > kSpecMaxCoefficientBits) {
        return Status(code, "COEF: coefficient_bits " + std::to_string(c.bits) +
                                " outside 2..24 in a lossy mode");
      }
      if (c.ppm_order != 0) return Status(code, "COEF: ppm_order must be 0 outside lossless-ppm");
      return Status::Ok();
  }
  return Status(code, "COEF: unknown coefficient_mode " + std::to_string(int(c.mode)));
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

namespace {

Result<std::vector<float>> DecodeCoefficientsUnguarded(const CoefficientCoding& c, uint32_t point_count,
                                              const CoefficientGeometry& geometry,
                                              ByteView payload, uint64_t payload_offset) {
  CSRBF_RETURN_IF_ERROR(ValidateCoefficientCoding(c, ErrorCode::kCorrupt));
  if (point_count > kSpecMaxPoints) {
    return Status(ErrorCode::kLimitExceeded, "COEF: point_count above 2^24", payload_offset);
  }
  // spec §3.4: the minimum payload size bounds every allocation below by
  // 64 bytes of output per payload byte.
  if (payload.size() < (uint64_t{point_count} + 7) / 8) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: " + std::to_string(payload.size()) +
                      " bytes is below the ceil(N/8) minimum of spec §3.4",
                  payload_offset);
  }
  switch (c.mode) {
    case CoefficientMode::kLosslessPpm:
      return DecodePpmFloats(payload, payload_offset, point_count, c.ppm_order, geometry);
    case CoefficientMode::kLosslessZstd:
      return DecodeShuffleZstd(payload, payload_offset, point_count);
    case CoefficientMode::kLossyUniform:
      return DecodeLossyUniform(payload, payload_offset, point_count, c.bits);
    case CoefficientMode::kLossyAdaptive:
      return DecodeLossyAdaptive(payload, payload_offset, point_count, c.bits);
    case CoefficientMode::kPredicted:
      return DecodePredictedMode(payload, payload_offset, point_count, geometry);
  }
  return Status(ErrorCode::kCorrupt, "COEF: unknown coefficient_mode", payload_offset);
}

}  // namespace

Result<std::vector<float>> DecodeCoefficients(const CoefficientCoding& c, uint32_t point_count,
                                              const CoefficientGeometry& geometry,
                                              ByteView payload, uint64_t payload_offset) {
  return GuardApi("DecodeCoefficients", [&] { return DecodeCoefficientsUnguarded(c, point_count, geometry, payload, payload_offset); });
}

}  // namespace csrbf
