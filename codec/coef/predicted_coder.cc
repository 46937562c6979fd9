// spec §10.13: coefficient mode 4, the prediction alone. The payload holds
// only the iteration count K; both sides take lambda = P[K] of spec §10.12,
// computed by the one implementation in coef_prediction.cc.
#include <string>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "codec/coef/predicted_mode.h"

namespace csrbf {
Result<std::vector<float>> DecodePredictedMode(ByteView payload, uint64_t offset, uint32_t n,
                                               const CoefficientGeometry& g) {
  if (payload.empty()) {
    return Status(ErrorCode::kTruncated, "COEF payload: no iteration-count byte", offset);
  }
  const int iterations = payload[0];
  if (iterations < 1 || iterations > kMaxPredictionIterations) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: predicted-mode iteration count " + std::to_string(iterations) +
                      " outside 1.." + std::to_string(kMaxPredictionIterations),
                  offset);
  }
  for (size_t k = 1; k < payload.size(); ++k) {
    if (payload[k] != 0) {
      return Status(ErrorCode::kCorrupt,
                    "COEF payload: nonzero byte after the iteration count (the predicted mode "
                    "holds only K and zero padding)",
                    offset + k);
    }
  }
  if (!g.complete(n)) {
    return Status(ErrorCode::kCorrupt,
                  "COEF payload: the predicted mode needs the decoded geometry (positions, "
                  "normals, sigma, delta), which is missing or invalid",
                  offset);
  }
  auto p = PredictCoefficients(g, n, iterations, PredictedModePairBudget(n));
  if (!p.ok() && p.status().code() == ErrorCode::kLimitExceeded) {
    return Status(ErrorCode::kLimitExceeded,
                  "COEF payload: the prediction needs more than " +
                      std::to_string(PredictedModePairBudget(n)) + " neighbour pairs (" +
                      std::to_string(kPredictedModePairsPerCoefficient) +
                      " per coefficient, the budget of spec §10.13.2): sigma is too wide "
                      "for the point spacing",
                  offset);
  }
  if (!p.ok()) return Status(p.status().code(), p.status().message(), offset);
  return ToArrayOrder(*p, n);
}

}  // namespace csrbf
