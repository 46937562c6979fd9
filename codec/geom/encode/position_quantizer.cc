// spec §5.2: quantization onto the position grid and the merging of points
// that share a cell (encoder side; dequantization is codec/geom/quantizer.cc).
#include <cmath>
#include <unordered_map>

#include "csrbf/position_coder.h"

namespace csrbf {
namespace {

uint32_t QuantizeAxis(double x, double lo, double extent, int bits) {
  const double step = std::ldexp(extent, -bits);
  if (!(step > 0)) return 0;
  const double q = std::floor((x - lo) / step);
  const double max = std::ldexp(1.0, bits) - 1;
  if (!(q > 0)) return 0;  // also NaN
  if (q >= max) return static_cast<uint32_t>(max);
  return static_cast<uint32_t>(q);
}

}  // namespace

Cell QuantizePosition(const Vec3& p, const QuantizationGrid& g) {
  return {QuantizeAxis(p.x, g.bbox_min.x, g.bbox_extent.x, g.bits),
          QuantizeAxis(p.y, g.bbox_min.y, g.bbox_extent.y, g.bits),
          QuantizeAxis(p.z, g.bbox_min.z, g.bbox_extent.z, g.bits)};
}

MergedCells QuantizeAndMerge(std::span<const Vec3> points, const QuantizationGrid& g) {
  MergedCells out;
  struct CellHash {
    size_t operator()(const Cell& c) const {
      uint64_t h = c.x * 0x9E3779B97F4A7C15ull;
      h ^= (h >> 29) + c.y * 0xBF58476D1CE4E5B9ull;
      h ^= (h >> 31) + c.z * 0x94D049BB133111EBull;
      return static_cast<size_t>(h ^ (h >> 32));
    }
  };
  std::unordered_map<Cell, uint32_t, CellHash> index;
  index.reserve(points.size());
  for (uint32_t i = 0; i < points.size(); ++i) {
    const Cell c = QuantizePosition(points[i], g);
    auto [it, inserted] = index.emplace(c, static_cast<uint32_t>(out.cells.size()));
    if (inserted) {
      out.cells.push_back(c);
      out.members.push_back({i});
    } else {
      out.members[it->second].push_back(i);
      ++out.merged_points;
    }
  }
  return out;
}

}  // namespace csrbf
