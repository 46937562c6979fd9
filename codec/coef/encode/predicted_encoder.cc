// spec §10.13: coefficient mode 4, encoding half: the payload holds only the
// iteration count K (codec/coef/predicted_coder.cc).
#include <string>
#include <vector>

#include "codec/coef/coef_internal.h"
#include "codec/coef/coef_prediction.h"
#include "codec/coef/predicted_mode.h"
#include "codec/coef/encode/coef_encoders.h"

namespace csrbf {

Result<Bytes> EncodePredictedMode(uint32_t n, int iterations, const CoefficientGeometry& g,
                                  std::vector<float>* decoded, uint64_t* pairs) {
  if (iterations < 0) iterations = kDefaultPredictedModeIterations;
  if (!g.complete(n)) {
    return Status(ErrorCode::kInvalidArgument,
                  "COEF: the predicted mode needs the decoded geometry (positions, normals, "
                  "halvings, sigma, delta) of all " + std::to_string(n) + " points");
  }
  uint64_t found = 0;
  auto p = PredictCoefficients(g, n, iterations, PredictedModePairBudget(n), &found);
  if (!p.ok()) {
    return Status(p.status().code(),
                  "COEF: the predicted mode allows " +
                      std::to_string(kPredictedModePairsPerCoefficient) +
                      " neighbour pairs per coefficient (spec §10.13) and this support has "
                      "more; a smaller beta or another coefficient mode fits");
  }
  if (pairs) *pairs = found;
  if (decoded) *decoded = ToArrayOrder(*p, n);
  return Bytes{uint8_t(iterations)};
}

}  // namespace csrbf
