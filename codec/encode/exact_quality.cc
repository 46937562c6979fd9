// The exact error of an encoded file (EncodeOptions::measure_exact_error):
// measured on the file decoded as any decoder would, so it is the figure
// csrbf-info --psnr prints for the same file and input.
#include <chrono>

#include "codec/encode/pipeline.h"
#include "csrbf/decoder.h"
#include "csrbf/exact_error.h"

namespace csrbf::encode_internal {

void MeasureExactQuality(const Bytes& file, const ScreenedInput& in, size_t input_points,
                         const EncodeOptions& opt, EncodeReport* rep) {
  if (!opt.measure_quality || !opt.measure_exact_error) return;
  const auto t0 = std::chrono::steady_clock::now();
  auto measure = [&]() -> Result<ExactErrorReport> {
    CSRBF_ASSIGN_OR_RETURN(DecodedFile decoded, DecodeFile(file));
    CSRBF_ASSIGN_OR_RETURN(Implicit f, decoded.MakeImplicit());
    std::span<const std::array<uint32_t, 3>> triangles;
    if (in.positions.size() == input_points) triangles = opt.input_triangles;
    ExactErrorOptions options = opt.exact_error;
    if (!(options.peak > 0)) options.peak = in.psnr_peak;
    return MeasureExactError(f, decoded.positions, {in.positions, in.normals, triangles}, options);
  };
  Result<ExactErrorReport> r = measure();
  if (r.ok()) {
    rep->exact = *r;
    rep->exact_measured = true;
  } else {
    rep->exact_error_status = r.status().ToString();
  }
  rep->t_exact = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace csrbf::encode_internal
