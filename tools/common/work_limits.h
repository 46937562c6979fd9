// The tools' work limits (csrbf-dec --work-limit, csrbf-info --work-limit):
// what a file can make them compute is bounded by what the user asked for
// (a resolution, a number of query points), with the library's default
// limits (csrbf/mesh.h, csrbf/implicit.h, csrbf/exact_error.h, render.h)
// each multiplied by one factor the user can raise.
#ifndef CSRBF_TOOLS_WORK_LIMITS_H_
#define CSRBF_TOOLS_WORK_LIMITS_H_

#include <cstddef>
#include <cstdint>

#include "csrbf/exact_error.h"
#include "csrbf/mesh.h"
#include "tools/common/render.h"

namespace csrbf::tools {

// The range of --work-limit.
inline constexpr long kMaxWorkFactor = long{1} << 20;

// limit * factor, saturating at cap.
uint64_t ScaledLimit(uint64_t limit, uint64_t factor, uint64_t cap = UINT64_MAX);

// Mesh options at `resolution` whose limits are the defaults times factor.
MeshOptions ScaledMeshOptions(int resolution, uint64_t factor);

// The center tests allowed for evaluating f (and grad f) at `queries`
// points: kDefaultCenterTestsPerQuery per point, times factor.
uint64_t ScaledEvaluationLimit(size_t queries, uint64_t factor);

// The pixel tests allowed for rendering `triangles` triangles.
RenderOptions ScaledRenderOptions(size_t triangles, uint64_t factor);

// The exact metric's evaluation limit (ExactErrorOptions::max_center_tests)
// for `reference_points` input points, times factor.
ExactErrorOptions ScaledExactErrorOptions(size_t reference_points, uint64_t factor);

// For error messages: the status with what --work-limit does appended when
// it is kLimitExceeded.
Status WithWorkLimitHint(const Status& s, uint64_t factor);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_WORK_LIMITS_H_
