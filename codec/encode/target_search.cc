// EncodeToTarget: search the point count for a PSNR or size goal.
//
// Curvature is computed once; each probe subsamples to its count (the
// subsampler picks alpha from the target, so each count gets its best
// support) and encodes. PSNR and size both grow (nearly) monotonically with
// n, so doubling then bisection finds the boundary in about 2 log2(N / n_min)
// probes; the answer is the best probe that met the goal, never an
// extrapolation.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <optional>
#include <string>

#include "codec/encode/pipeline.h"
#include "csrbf/encoder.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

using encode_internal::EncodeKept;
using encode_internal::Selection;
using encode_internal::SelectPoints;

struct Probe {
  size_t n = 0;
  Bytes file;
  EncodeReport rep;
};

// What one count search needs; shared by the searches at each bit depth.
struct SearchContext {
  std::span<const Vec3> positions, normals;  // screened (ScreenInput)
  double psnr_peak = 0;
  const Selection* selection = nullptr;  // null for a one-point input
  EncodeReport base;                     // curvature timings
  double target_psnr_db = 0;
  uint64_t target_bytes = 0;
  std::function<void(const char*, double)> progress;
  int probes = 0;
  int expected_probes = 16;
};

// The best probe over the point count for the goal, with `opt`'s bit depths.
Result<Probe> SearchCount(SearchContext& ctx, const EncodeOptions& opt) {
  const std::span<const Vec3> positions = ctx.positions, normals = ctx.normals;
  const double target_psnr_db = ctx.target_psnr_db;
  const uint64_t target_bytes = ctx.target_bytes;
  const size_t n_max = positions.size();
  // The search starts small (cheap probes first: the solve grows with n).
  const size_t n_min = std::min(n_max, std::max<size_t>(64, n_max / 256));

  auto probe = [&](size_t n) -> Result<Probe> {
    EncodeReport rep = ctx.base;
    std::vector<uint32_t> kept;
    if (n >= n_max || !ctx.selection) {
      kept.resize(n_max);
      for (size_t i = 0; i < n_max; ++i) kept[i] = uint32_t(i);
    } else {
      CSRBF_ASSIGN_OR_RETURN(kept, SelectPoints(*ctx.selection, opt, uint32_t(n), &rep));
    }
    CSRBF_ASSIGN_OR_RETURN(Bytes file, EncodeKept(positions, normals, kept, opt, &rep,
                                                  ctx.selection, ctx.psnr_peak));
    rep.stop_reason = "target-search";
    return Probe{n, std::move(file), rep};
  };
  auto meets = [&](const Probe& p) {
    return target_psnr_db > 0 ? p.rep.psnr_db >= target_psnr_db : p.file.size() <= target_bytes;
  };

  // Both goals are monotone in n: a PSNR goal is met from some n up, a size
  // goal up to some n. Find a bracket [lo, hi] by doubling from n_min, then
  // bisect it in log n (PSNR grows about linearly in log n).
  const bool grow_meets = target_psnr_db > 0;
  auto run = [&](size_t n) -> Result<Probe> {
    ++ctx.probes;
    if (ctx.progress)
      ctx.progress("searching point count", std::min(0.95, double(ctx.probes) / ctx.expected_probes));
    return probe(n);
  };
  CSRBF_ASSIGN_OR_RETURN(Probe first, run(n_min));
  std::optional<Probe> good;  // the best probe meeting the goal so far
  size_t lo = n_min, hi = n_min;
  if (meets(first) == grow_meets) {
    good = std::move(first);  // PSNR met at n_min already, or the size exceeded there
    if (!grow_meets) {
      return Status(ErrorCode::kInvalidArgument,
                    "no point count fits " + std::to_string(target_bytes) +
                        " bytes; the smallest file is " + std::to_string(good->file.size()) +
                        " bytes at " + std::to_string(n_min) + " points");
    }
  } else {
    if (!grow_meets) good = std::move(first);
    double best_psnr = first.rep.psnr_db;
    for (;;) {
      if (hi == n_max) {
        if (!grow_meets) break;  // everything fits: keep all points
        char m[160];
        std::snprintf(m, sizeof m,
                      "no point count reaches %.2f dB; the best is %.2f dB with all %zu points",
                      target_psnr_db, best_psnr, n_max);
        return Status(ErrorCode::kInvalidArgument, m);
      }
      lo = hi;
      hi = std::min(n_max, 2 * hi);
      CSRBF_ASSIGN_OR_RETURN(Probe p, run(hi));
      best_psnr = std::max(best_psnr, p.rep.psnr_db);
      const bool ok = meets(p);
      if (ok) good = std::move(p);
      if (ok == grow_meets) break;  // bracket found: goal flips between lo and hi
    }
    if (!grow_meets && good && good->n == n_max) {
      // every level fits
    } else {
      while (hi - lo > std::max<size_t>(1, lo / 100)) {
        size_t mid = size_t(std::llround(std::sqrt(double(lo) * double(hi))));
        mid = std::clamp(mid, lo + 1, hi - 1);
        CSRBF_ASSIGN_OR_RETURN(Probe p, run(mid));
        const bool ok = meets(p);
        if (ok == grow_meets) hi = mid; else lo = mid;
        if (ok) good = std::move(p);
      }
    }
  }
  return std::move(*good);
}

Result<Bytes> EncodeToTargetUnguarded(std::span<const Vec3> positions, std::span<const Vec3> normals,
                             const EncodeOptions& options, double target_psnr_db,
                             uint64_t target_bytes, EncodeReport* report, std::string* choice) {
  using namespace encode_internal;
  if ((target_psnr_db > 0) == (target_bytes > 0))
    return Status(ErrorCode::kInvalidArgument, "EncodeToTarget: set exactly one target");
  CSRBF_RETURN_IF_ERROR(ValidateEncodeInput(positions, normals, options));
  EncodeOptions opt = options;
  opt.measure_quality = target_psnr_db > 0 || options.measure_quality;
  opt.progress = nullptr;  // per-probe stages would make the bar jump back

  SearchContext ctx;
  const ScreenedInput in = ScreenInput(positions, normals, options, &ctx.base);
  ctx.positions = in.positions;
  ctx.normals = in.normals;
  ctx.psnr_peak = in.psnr_peak;
  ctx.target_psnr_db = target_psnr_db;
  ctx.target_bytes = target_bytes;
  ctx.progress = options.progress;
  if (ctx.progress) ctx.progress("curvature", kProgressCurvature);
  std::optional<Selection> selection;
  if (in.positions.size() > 1) {
    // Every count may be probed: the selection sees the whole input unless
    // told otherwise.
    CSRBF_ASSIGN_OR_RETURN(Selection s, PrepareSelection(in.positions, in.normals, opt, &ctx.base,
                                                         opt.selection_points));
    selection = std::move(s);
    ctx.selection = &*selection;
  }

  // Bit depths to try: the given ones and, unless told not to, two cheaper
  // settings (measured on the bunny: normal bits below 8 and a position bit
  // less often cost nothing visible at low point counts).
  std::vector<std::pair<int, int>> depths = {{opt.position_bits, opt.normal_bits}};
  if (opt.search_bit_depths) {
    const int n2 = std::max(kSpecMinNormalBits, opt.normal_bits - 2);
    const int v1 = std::max(kSpecMinPositionBits, opt.position_bits - 1);
    for (std::pair<int, int> d : {std::pair{opt.position_bits, n2}, std::pair{v1, n2}})
      if (std::find(depths.begin(), depths.end(), d) == depths.end()) depths.push_back(d);
  }
  ctx.expected_probes = 14 * int(depths.size());
  std::optional<Probe> best;
  std::pair<int, int> best_depth;
  Status first_error;
  for (const auto& [v, nb] : depths) {
    EncodeOptions o = opt;
    o.position_bits = v;
    o.normal_bits = nb;
    Result<Probe> p = SearchCount(ctx, o);
    if (!p.ok()) {
      if (first_error.ok()) first_error = p.status();
      continue;
    }
    const bool better = !best || (target_psnr_db > 0 ? p->file.size() < best->file.size()
                                                     : p->rep.psnr_db > best->rep.psnr_db);
    if (better) {
      best = std::move(p).value();
      best_depth = {v, nb};
    }
  }
  if (!best) return first_error;
  if (choice) {
    char m[240];
    std::snprintf(m, sizeof m,
                  "target search: %zu of %zu points, %d-bit positions, %d-bit normals "
                  "(%d probes over %zu bit depths): %.2f dB, %zu bytes",
                  best->n, in.positions.size(), best_depth.first, best_depth.second, ctx.probes,
                  depths.size(), best->rep.psnr_db, best->file.size());
    *choice = m;
  }
  best->rep.input_points = uint32_t(positions.size());
  // The exact error of the chosen file only (the probes compare the paper's figure).
  encode_internal::MeasureExactQuality(best->file, in, positions.size(), options, &best->rep);
  if (report) *report = best->rep;
  if (ctx.progress) ctx.progress("done", 1.0);
  return std::move(best->file);
}

}  // namespace

Result<Bytes> EncodeToTarget(std::span<const Vec3> positions, std::span<const Vec3> normals,
                             const EncodeOptions& options, double target_psnr_db,
                             uint64_t target_bytes, EncodeReport* report, std::string* choice) {
  return GuardApi("EncodeToTarget", [&] { return EncodeToTargetUnguarded(positions, normals, options, target_psnr_db, target_bytes, report, choice); });
}

}  // namespace csrbf
