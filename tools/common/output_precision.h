// How precisely csrbf-dec writes coordinates. Binary32 keeps ordinary files
// small, but far from the origin its spacing grows past what the data
// resolves (at 3e6 it is 0.25: a scan georeferenced in metres would snap to
// quarter metres). So coordinates are written as binary64 whenever binary32's
// spacing at the largest magnitude present exceeds a quarter of the
// resolution the data has: the position step of spec §5.2 for decoded
// points, the grid cell for a mesh.
#ifndef CSRBF_TOOLS_OUTPUT_PRECISION_H_
#define CSRBF_TOOLS_OUTPUT_PRECISION_H_

#include <span>

#include "csrbf/header.h"
#include "csrbf/vec3.h"

namespace csrbf::tools {

// True when binary32 cannot hold every coordinate of `points` to a quarter
// of `resolution` (always when resolution <= 0 and a coordinate is not 0).
bool NeedsFloat64(std::span<const Vec3> points, double resolution);

// The finest position step of a file (spec §5.2: extent / 2^V, over the
// axes of nonzero extent; 0 when every extent is 0).
double PositionStep(const Header& header);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_OUTPUT_PRECISION_H_
