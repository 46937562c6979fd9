#include "tools/bench/frontier.h"

#include <algorithm>
#include <cmath>

namespace csrbf::bench {

std::vector<RatePoint> ParetoFrontier(std::vector<RatePoint> points) {
  std::erase_if(points, [](const RatePoint& p) {
    return !std::isfinite(p.psnr_db) || !std::isfinite(p.bytes) || !(p.bytes > 0);
  });
  // Best PSNR first; keep a point when it is smaller than every better one.
  std::sort(points.begin(), points.end(), [](const RatePoint& a, const RatePoint& b) {
    return a.psnr_db != b.psnr_db ? a.psnr_db > b.psnr_db : a.bytes < b.bytes;
  });
  std::vector<RatePoint> front;
  for (const RatePoint& p : points)
    if (front.empty() || p.bytes < front.back().bytes) front.push_back(p);
  std::reverse(front.begin(), front.end());
  return front;
}

FrontierBytes BytesAt(const std::vector<RatePoint>& f, double psnr_db) {
  FrontierBytes r;
  if (f.empty() || !std::isfinite(psnr_db)) return r;
  if (psnr_db < f.front().psnr_db) {
    r.where = FrontierBytes::Where::kBelow;
    r.bytes = f.front().bytes;
    return r;
  }
  if (psnr_db > f.back().psnr_db) {
    r.where = FrontierBytes::Where::kAbove;
    r.bytes = f.back().bytes;
    return r;
  }
  r.where = FrontierBytes::Where::kInside;
  r.bytes = f.back().bytes;
  for (size_t i = 0; i + 1 < f.size(); ++i) {
    if (psnr_db <= f[i + 1].psnr_db) {
      const double w = (psnr_db - f[i].psnr_db) / (f[i + 1].psnr_db - f[i].psnr_db);
      r.bytes = std::exp((1 - w) * std::log(f[i].bytes) + w * std::log(f[i + 1].bytes));
      break;
    }
  }
  return r;
}

}  // namespace csrbf::bench
