// spec §10: the COEF stream API, decoding half: mode dispatch and the checks
// every mode shares (the encoding half is codec/coef/encode/coefficient_encoder.cc).
#include "csrbf/coefficient_coder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {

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
