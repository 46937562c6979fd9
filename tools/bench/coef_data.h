// Coefficients for the coefficient benchmark, made by the library's own
// pipeline so that the figures are those of real files.
//
// Recipe (issue #8): read the model with ReadPlyFile (normals from the faces),
// csrbf::Encode with target_points = N, Wendland C2, beta = 2 (sigma = 2 x
// RecommendedSupportSize of the kept points), the lossless PPM coefficient
// mode (so the stored values are the fit's float32 output, not values already
// quantized by a lossy mode), no quality measurement; then DecodeFile, which
// gives the float32 coefficients exactly as stored, in file order (spec
// §10.1), with the decoded geometry the COEF coders may use.
#ifndef CSRBF_TOOLS_BENCH_COEF_DATA_H_
#define CSRBF_TOOLS_BENCH_COEF_DATA_H_

#include <cstdint>
#include <string>
#include <vector>

#include "csrbf/coefficient_coder.h"
#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/offsurface.h"
#include "csrbf/ply.h"
#include "csrbf/vec3.h"

namespace csrbf::bench {

struct CoefData {
  std::vector<Vec3> original;   // every input vertex (the PSNR set)
  std::vector<Vec3> positions;  // N decoded surface centers, point order (spec §5.2)
  std::vector<Vec3> normals;    // N decoded unit normals (spec §9)
  std::vector<uint8_t> halvings; // N off-surface halvings (spec §7)
  std::vector<Vec3> centers;    // 2N rebuilt centers: positions, then partners (spec §5.3)
  std::vector<double> targets;  // 2N fit targets (spec §5.3)
  std::vector<float> lambda;    // 2N stored coefficients: surface, then partners
  double sigma = 0, delta = 0;
  Kernel kernel = Kernel::kC2;
  uint32_t requested = 0;       // the target_points asked for (N may be smaller after merges)

  // What a file decoder hands the COEF coder (spec §10.4).
  CoefficientGeometry geometry() const {
    return CoefficientGeometry(centers, targets, kernel, sigma);
  }
};

// Empty lambda when the model is absent or the pipeline fails.
inline CoefData MakeBunnyCoefficients(const std::string& ply, size_t target) {
  CoefData d;
  d.requested = uint32_t(target);
  auto cloud = ReadPlyFile(ply);
  if (!cloud.ok() || cloud->normals.size() != cloud->positions.size()) return d;
  EncodeOptions o;
  o.target_points = uint32_t(target);
  o.kernel = Kernel::kC2;
  o.beta = 2.0;
  o.measure_quality = false;
  o.coefficients = {CoefficientMode::kLosslessPpm, 0, 1};
  auto file = Encode(cloud->positions, cloud->normals, o, nullptr);
  if (!file.ok()) return d;
  auto dec = DecodeFile(*file);
  if (!dec.ok()) return d;
  d.original = std::move(cloud->positions);
  d.positions = std::move(dec->positions);
  d.normals = std::move(dec->normals);
  d.halvings = std::move(dec->halvings);
  d.centers = std::move(dec->centers);
  d.lambda = std::move(dec->coefficients);
  d.sigma = dec->header.sigma;
  d.delta = dec->header.delta;
  d.kernel = dec->header.kernel;
  auto targets = BuildTargets(d.positions.size(), d.delta, d.halvings);
  if (targets.ok()) d.targets = std::move(targets).value();
  return d;
}

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_COEF_DATA_H_
