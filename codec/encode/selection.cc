// The selection stages of the encoder (pipeline.h): MPU curvature of the
// input, prioritized subsampling to a count, and the kept points moved onto
// the MPU surface.
#include <cmath>
#include <memory>
#include <utility>

#include "codec/encode/pipeline.h"
#include "csrbf/curvature.h"
#include "csrbf/normalize.h"
#include "csrbf/subsample.h"

namespace csrbf::encode_internal {

Result<Selection> PrepareSelection(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   const EncodeOptions& opt, EncodeReport* rep) {
  // Curvature and eq. 9 run in normalized coordinates (bbox diagonal 1), so
  // that alpha and epsilon mean the same on every model.
  Selection s;
  s.transform = ComputeNormalization(positions);
  s.normalized = ApplyNormalization(s.transform, positions);
  std::vector<Vec3> unit(positions.size());
  for (size_t i = 0; i < unit.size(); ++i) unit[i] = Unit(normals[i]);
  if (opt.progress) opt.progress("curvature", 0.0);
  auto t0 = Clock::now();
  // EstimateCurvatures in two steps, keeping the implicit for SmoothKept.
  const MpuOptions mpu_options;
  CSRBF_ASSIGN_OR_RETURN(MpuImplicit mpu, MpuImplicit::Build(s.normalized, unit, mpu_options));
  s.max_curvature = MaxAbsCurvatures(CurvaturesOf(mpu, s.normalized, mpu_options.threads));
  s.surface = std::make_shared<const MpuImplicit>(std::move(mpu));
  rep->t_curvature = Since(t0);
  return s;
}

Result<std::vector<uint32_t>> SelectPoints(const Selection& s, const EncodeOptions& opt,
                                           uint32_t target_points, EncodeReport* rep) {
  if (opt.progress) opt.progress("subsampling", 0.3);
  auto t0 = Clock::now();
  SubsampleOptions so;
  so.alpha = opt.alpha;  // 0: the subsampler picks alpha from the target
  if (opt.epsilon_relative >= 0) so.epsilon_relative = opt.epsilon_relative;
  if (target_points > 0) {
    so.target_points = target_points;
  } else {
    so.target_points = opt.target_points;
    so.target_ratio = opt.target_points ? 0 : opt.target_ratio;
  }
  // Points alone in their support are kept (the paper's minimal density):
  // removing them opens holes. The run may then stop above the target, and
  // the report says so.
  so.min_density = true;
  // The automatic alpha aims the minimal density just below the target but
  // can land a little above it; then the subsampler widens the support so
  // that the count asked for is met.
  so.meet_target = true;
  CSRBF_ASSIGN_OR_RETURN(SubsampleResult sr, Subsample(s.normalized, s.max_curvature, so));
  rep->t_subsample = Since(t0);
  rep->stop_reason = sr.stop_reason == SubsampleResult::StopReason::kMinimalDensity
                         ? "minimal-density" : "target";
  rep->sigma_subsample = s.transform.InvertLength(sr.sigma);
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
