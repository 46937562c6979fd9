// The selection stages of the encoder (pipeline.h): MPU curvature of the
// input, prioritized subsampling to a count, and the kept points moved onto
// the MPU surface.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include "codec/encode/pipeline.h"
#include "csrbf/curvature.h"
#include "csrbf/normalize.h"
#include "csrbf/subsample.h"

namespace csrbf::encode_internal {

std::vector<uint32_t> UniformSubset(size_t n, size_t count) {
  std::vector<uint32_t> out;
  if (count >= n) {
    out.resize(n);
    for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint32_t>(i);
    return out;
  }
  out.reserve(count);
  // SplitMix64 (a fixed, portable generator; std:: distributions are not
  // portable); each index is taken with probability needed / remaining.
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&state] {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  // Integer draws keep the count exact: once the indices left are as many
  // as are needed, every one is taken. (The modulo's bias is below 2^-32.)
  for (size_t i = 0; i < n && out.size() < count; ++i) {
    if (next() % (n - i) < count - out.size()) out.push_back(static_cast<uint32_t>(i));
  }
  return out;
}

uint32_t SelectionSize(const EncodeOptions& opt, size_t input_points, uint64_t target) {
  uint64_t size = input_points;
  if (opt.selection_points > 0) {
    size = opt.selection_points;
  } else if (target > 0) {
    size = std::max<uint64_t>(kSelectionMinPoints, kSelectionOversampling * target);
  }
  return static_cast<uint32_t>(std::min<uint64_t>(size, input_points));
}

Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep,
                                   uint32_t selection_points) {
  // Curvature and eq. 9 run in normalized coordinates (bbox diagonal 1), so
  // that alpha and epsilon mean the same on every model.
  Selection s;
  s.transform = ComputeNormalization(positions);
  std::vector<Vec3> unit;
  if (selection_points > 0 && selection_points < positions.size()) {
    s.subset = UniformSubset(positions.size(), selection_points);
    s.input_size = positions.size();
    s.normalized.resize(s.subset.size());
    unit.resize(s.subset.size());
    for (size_t t = 0; t < s.subset.size(); ++t) {
      s.normalized[t] = s.transform.Apply(positions[s.subset[t]]);
      unit[t] = Unit(normals[s.subset[t]]);
    }
  } else {
    s.normalized = ApplyNormalization(s.transform, positions);
    unit.resize(positions.size());
    for (size_t i = 0; i < unit.size(); ++i) unit[i] = Unit(normals[i]);
  }
  rep->selection_points = static_cast<uint32_t>(s.normalized.size());
  // The MPU build and the curvature evaluation share the curvature stage's
  // part of the bar about equally (measured: 30 s and 34 s on 2M points).
  const double span = kProgressSubsampling - kProgressCurvature;
  auto report = [&](double from, double part) -> std::function<void(double)> {
    if (!opt.progress) return nullptr;
    return [&opt, from, part, span](double f) {
      opt.progress("curvature", kProgressCurvature + span * (from + part * f));
    };
  };
  if (opt.progress) opt.progress("curvature", kProgressCurvature);
  auto t0 = Clock::now();
  // EstimateCurvatures in two steps, keeping the implicit for SmoothKept.
  MpuOptions mpu_options;
  mpu_options.progress = report(0.0, 0.5);
  CSRBF_ASSIGN_OR_RETURN(MpuImplicit mpu, MpuImplicit::Build(s.normalized, unit, mpu_options));
  s.max_curvature = MaxAbsCurvatures(
      CurvaturesOf(mpu, s.normalized, mpu_options.threads, report(0.5, 0.5)));
  s.surface = std::make_shared<const MpuImplicit>(std::move(mpu));
  rep->t_curvature = Since(t0);
  return s;
}

Result<std::vector<uint32_t>> SelectPoints(const Selection& s, const EncodeOptions& opt,
                                           uint32_t target_points, EncodeReport* rep) {
  if (opt.progress) opt.progress("subsampling", kProgressSubsampling);
  auto t0 = Clock::now();
  SubsampleOptions so;
  so.alpha = opt.alpha;  // 0: the subsampler picks alpha from the target
  if (opt.epsilon_relative >= 0) so.epsilon_relative = opt.epsilon_relative;
  // Automatic (< 0) is Encode's choice between candidates; here, and in
  // EncodeToTarget's probes, it is the paper's cost.
  so.density_exponent = opt.density_exponent > 0 ? opt.density_exponent : 0;
  if (target_points > 0) {
    so.target_points = target_points;
  } else {
    so.target_points = opt.target_points;
    so.target_ratio = opt.target_points ? 0 : opt.target_ratio;
  }
  // A ratio is of the input, not of the subset the selection runs on.
  if (!s.subset.empty() && so.target_ratio > 0 && so.target_points == 0) {
    so.target_points = static_cast<uint32_t>(std::min<double>(
        double(s.normalized.size()), std::ceil(so.target_ratio * double(s.input_size))));
    so.target_ratio = 0;
  }
  // Points alone in their support are kept (the paper's minimal density):
  // removing them opens holes. The run may then stop above the target, and
  // the report says so.
  so.min_density = true;
  // The automatic alpha aims the minimal density just below the target but
  // can land a little above it; then the subsampler widens the support so
  // that the count asked for is met.
  so.meet_target = true;
  if (opt.progress) {
    so.progress = [&opt](double f) {
      opt.progress("subsampling",
                   kProgressSubsampling + (kProgressGeometry - kProgressSubsampling) * f);
    };
  }
  CSRBF_ASSIGN_OR_RETURN(SubsampleResult sr, Subsample(s.normalized, s.max_curvature, so,
                                                           s.subsample_cache.get()));
  rep->t_subsample = Since(t0);
  rep->stop_reason = sr.stop_reason == SubsampleResult::StopReason::kMinimalDensity
                         ? "minimal-density" : "target";
  rep->sigma_subsample = s.transform.InvertLength(sr.sigma);
  if (!s.subset.empty()) {
    for (uint32_t& i : sr.kept) i = s.subset[i];  // ascending stays ascending
  }
  return std::move(sr.kept);
}

KeptGeometry SmoothKept(const MpuImplicit& surface, const NormalizeTransform& transform,
                        std::span<const Vec3> positions, std::span<const Vec3> normals,
                        std::span<const uint32_t> kept, double max_move, bool positions_too,
                        bool normals_too) {
  KeptGeometry g;
  g.positions.resize(kept.size());
  g.normals.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    const Vec3 p0 = transform.Apply(positions[kept[i]]);
    const Vec3 n0 = Unit(normals[kept[i]]);
    g.positions[i] = positions[kept[i]];
    g.normals[i] = n0;
    Vec3 q = p0;
    bool ok = true;
    for (int step = 0; step < (positions_too ? 2 : 0) && ok; ++step) {
      const ImplicitJet jet = surface.Evaluate(q);
      const double g2 = Dot(jet.gradient, jet.gradient);
      ok = std::fabs(jet.value) < 1e29 && g2 > 0 && std::isfinite(g2);
      if (ok) q = q - (jet.value / g2) * jet.gradient;
    }
    if (!ok || !(Norm(q - p0) <= max_move)) continue;
    Vec3 n = n0;
    if (normals_too) {
      const ImplicitJet jet = surface.Evaluate(q);
      const double len = Norm(jet.gradient);
      // The MPU is positive outside, where the input normals point; a
      // gradient against the input normal means the fit is wrong there.
      if (!(std::fabs(jet.value) < 1e29 && len > 0 && Dot(jet.gradient, n0) > 0)) continue;
      n = (1.0 / len) * jet.gradient;
    }
    g.positions[i] = transform.Invert(q);
    g.normals[i] = n;
    ++g.moved;
  }
  return g;
}

}  // namespace csrbf::encode_internal
