// SurfaceCoverage (surface_coverage.h).
#include "fit/mesh/surface_coverage.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "codec/geom/normal_neighbours.h"

namespace csrbf::mesh_internal {
namespace {

std::vector<double> Spacings(std::span<const Vec3> points, int neighbour, double min_spacing) {
  std::vector<double> s(points.size(), std::numeric_limits<double>::infinity());
  const std::vector<uint32_t> rows = geom::NearestNeighbours(points, neighbour);
  const size_t k = static_cast<size_t>(neighbour);
  for (size_t i = 0; i < points.size(); ++i) {
    const uint32_t j = rows[i * k + k - 1];
    if (j != geom::kNoNeighbour) s[i] = std::max(Norm(points[j] - points[i]), min_spacing);
  }
  return s;
}

// About the median spacing (so a query near the surface visits a few cells),
// grown until the grid has O(N) cells.
double GridCell(std::span<const Vec3> points, const std::vector<double>& spacing) {
  std::vector<double> finite;
  for (double s : spacing)
    if (std::isfinite(s)) finite.push_back(s);
  const auto [lo, hi] = BoundingBox(points);
  double reach = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!finite.empty()) {
    const size_t half = finite.size() / 2;
    std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(half),
                     finite.end());
    reach = finite[half];
  }
  if (!(reach > 0)) reach = 1;
  return CellGrid::SupportCell(reach, lo, hi, points.size());
}

}  // namespace

SurfaceCoverage::SurfaceCoverage(std::span<const Vec3> points, int neighbour, double min_spacing)
    : points_(points.begin(), points.end()),
      spacing_(Spacings(points, neighbour, min_spacing)),
      grid_(points, GridCell(points, spacing_), std::max<uint64_t>(4 * points.size(), 4096)) {
  // Into the grid's visiting order, so a query reads contiguous memory.
  std::vector<Vec3> p(points.size());
  std::vector<double> s(points.size());
  for (size_t q = 0; q < points.size(); ++q) {
    p[q] = points_[grid_.order()[q]];
    s[q] = spacing_[grid_.order()[q]];
  }

  points_ = std::move(p);
  spacing_ = std::move(s);
}

double SurfaceCoverage::Ratio(const Vec3& x, uint64_t* work) const {
  uint32_t rank = 0;
  const double d2 = grid_.NearestSquared(
      x,
      [&](uint32_t q) {
        const Vec3 d = x - points_[q];
        return Dot(d, d);
      },
      &rank, work);
  if (!std::isfinite(d2)) return std::numeric_limits<double>::infinity();
  return std::sqrt(d2) / spacing_[rank];
}

}  // namespace csrbf::mesh_internal
