// Internal: which points lie near the decoded surface points (the kept
// on-surface centers), relative to how densely those points sample the
// surface there. The gate of ExtractMesh (MeshOptions::coverage_radius).
//
// Spacing. Point i's spacing s_i is the distance to its k-th nearest other
// surface point (the exact neighbours of spec §9.4.1, codec/geom), at least
// `min_spacing`. The true surface lies within about s of some surface point
// (they sample it); a zero set that goes on past the data (a sheet, or a
// cap across the boundary of an open scan) lies farther.
//
// Ratio. For a query x, Ratio(x) = |x - p| / s_p with p the surface point
// nearest to x: below about 1 on the sampled surface, growing with the
// distance beyond it.
//
// Work: building is the neighbour search (O(N)); a query searches rings of
// a grid of cells about the median spacing wide (CellGrid::NearestSquared)
// and adds the cells and points it visited to the caller's counter, so a
// caller bounding a file's work counts it with the rest.
#ifndef CSRBF_FIT_MESH_SURFACE_COVERAGE_H_
#define CSRBF_FIT_MESH_SURFACE_COVERAGE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/vec3.h"
#include "format/cell_grid.h"

namespace csrbf::mesh_internal {

class SurfaceCoverage {
 public:
  // `points` non-empty, finite, at most 2^32 - 1; 1 <= neighbour <= 32;
  // min_spacing > 0. With no k-th neighbour (k or fewer points) every
  // spacing is +infinity (everything is covered).
  SurfaceCoverage(std::span<const Vec3> points, int neighbour, double min_spacing);

  double Ratio(const Vec3& x, uint64_t* work) const;

 private:
  std::vector<Vec3> points_;    // in the grid's visiting order
  std::vector<double> spacing_; // of points_[rank]
  CellGrid grid_;
};

}  // namespace csrbf::mesh_internal

#endif  // CSRBF_FIT_MESH_SURFACE_COVERAGE_H_
