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
#include <numeric>
#include <optional>
#include <string>

#include "codec/encode/pipeline.h"
#include "csrbf/encoder.h"

namespace csrbf {

Result<Bytes> EncodeToTarget(std::span<const Vec3> positions, std::span<const Vec3> normals,
                             const EncodeOptions& options, double target_psnr_db,
                             uint64_t target_bytes, EncodeReport* report, std::string* choice) {
  using namespace encode_internal;
  if ((target_psnr_db > 0) == (target_bytes > 0))
    return Status(ErrorCode::kInvalidArgument, "EncodeToTarget: set exactly one target");
  CSRBF_RETURN_IF_ERROR(ValidateEncodeInput(positions, normals, options));
  EncodeOptions opt = options;
  opt.measure_quality = target_psnr_db > 0 || options.measure_quality;
  auto progress = opt.progress;
  opt.progress = nullptr;  // per-probe stages would make the bar jump back

  EncodeReport base;
  if (progress) progress("curvature", 0.0);
  const size_t n_max = positions.size();
  std::optional<Selection> selection;
  if (n_max > 1) {
    CSRBF_ASSIGN_OR_RETURN(Selection s, PrepareSelection(positions, normals, opt, &base));
    selection = std::move(s);
  }
  // The search starts small (cheap probes first: the solve grows with n).
  const size_t n_min = std::min(n_max, std::max<size_t>(64, n_max / 256));

  struct Probe {
    size_t n;
    Bytes file;
    EncodeReport rep;
  };
  auto probe = [&](size_t n) -> Result<Probe> {
    EncodeReport rep = base;
    std::vector<uint32_t> kept;
    if (n >= n_max || !selection) {
      kept.resize(n_max);
      for (size_t i = 0; i < n_max; ++i) kept[i] = uint32_t(i);
    } else {
      CSRBF_ASSIGN_OR_RETURN(kept, SelectPoints(*selection, opt, uint32_t(n), &rep));
    }
    CSRBF_ASSIGN_OR_RETURN(Bytes file, EncodeKept(positions, normals, kept, opt, &rep));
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
  int probes = 0;
  auto run = [&](size_t n) -> Result<Probe> {
    ++probes;
    if (progress) progress("searching point count", std::min(0.95, probes / 16.0));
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
  Probe* best = &*good;
  if (choice) {
    char m[200];
    std::snprintf(m, sizeof m, "target search: %zu points (of %zu..%zu) after %d probes: %.2f dB, %zu bytes",
                  best->n, n_min, n_max, probes, best->rep.psnr_db, best->file.size());
    *choice = m;
  }
  if (report) *report = best->rep;
  if (progress) progress("done", 1.0);
  return std::move(best->file);
}

}  // namespace csrbf
