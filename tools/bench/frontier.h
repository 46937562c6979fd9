// Rate-distortion frontiers and the equal-quality ratio of issue 17: the
// Pareto set of (PSNR, bytes) points (none both smaller and at least as
// good), and its bytes at a given PSNR, interpolated linearly in log bytes
// between neighbouring frontier points (file size grows about exponentially
// with PSNR, so this is the natural straight line between them).
#ifndef CSRBF_TOOLS_BENCH_FRONTIER_H_
#define CSRBF_TOOLS_BENCH_FRONTIER_H_

#include <cstdint>
#include <optional>
#include <vector>

namespace csrbf::bench {

struct RatePoint {
  double psnr_db = 0;
  double bytes = 0;
};

// The Pareto frontier of `points` (non-finite or non-positive entries are
// dropped), by increasing PSNR and strictly increasing bytes.
std::vector<RatePoint> ParetoFrontier(std::vector<RatePoint> points);

// Where `psnr_db` falls relative to a frontier.
struct FrontierBytes {
  enum class Where { kInside, kBelow, kAbove, kEmpty } where = Where::kEmpty;
  // kInside: the interpolated bytes. kBelow (PSNR under the frontier's
  // lowest): the lowest point's bytes, an upper bound of the frontier's
  // bytes there (so ours / it is a lower bound of the ratio). kAbove: the
  // highest point's bytes (the frontier does not reach the PSNR).
  double bytes = 0;
};
FrontierBytes BytesAt(const std::vector<RatePoint>& frontier, double psnr_db);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_FRONTIER_H_
