// max(|k1|, |k2|) per point: what the subsampler's eq. 9 takes.
#include "csrbf/curvature.h"

namespace csrbf {

std::vector<double> MaxAbsCurvatures(std::span<const PrincipalCurvatures> curvatures) {
  std::vector<double> out(curvatures.size());
  for (size_t i = 0; i < curvatures.size(); ++i) out[i] = MaxAbsCurvature(curvatures[i]);
  return out;
}

}  // namespace csrbf
