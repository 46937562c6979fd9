// The encoder options of the C API (csrbf.h, "ENCODING"): csrbf::EncodeOptions
// plus the goal that picks Encode or EncodeToTarget, set one field at a time
// so that the struct can grow without breaking callers.
#include <cmath>
#include <string>

#include "capi/capi_internal.h"
#include "capi/encode/encode_internal.h"
#include "csrbf/coefficient_coder.h"
#include "csrbf/limits.h"

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

namespace {

// Runs `set` on the options after the NULL check.
template <typename Set>
csrbf_status Setter(csrbf_encode_options* o, Set&& set) {
  return Guarded([&] {
    if (!o) return InvalidArgument("encode options is NULL");
    return set(*o);
  });
}

// Clears every point-count goal, so that the one set next is the only one.
void ClearGoal(csrbf_encode_options& o) {
  o.options.target_points = 0;
  o.options.target_ratio = 0;
  o.options.min_density = false;
  o.target_psnr_db = 0;
  o.target_bytes = 0;
}

// A bit depth set by the caller, which the target searches then keep.
csrbf_status SetBits(csrbf_encode_options* options, int bits, int min, int max,
                     int csrbf::EncodeOptions::*field, const char* name) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (bits < min || bits > max) {
      return InvalidArgument(std::string(name) + " " + std::to_string(bits) + " is not in " +
                             std::to_string(min) + ".." + std::to_string(max));
    }
    o.options.*field = bits;
    o.options.search_bit_depths = false;  // the caller's choice, not the search's
    return csrbf::Status::Ok();
  });
}

}  // namespace

extern "C" {

csrbf_status csrbf_encode_options_create(csrbf_encode_options** out) {
  return csrbf::capi::CreateDefault(out);
}

csrbf_status csrbf_encode_options_set_point_count(csrbf_encode_options* options,
                                                  uint32_t point_count) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (point_count < 1 || point_count > csrbf::kSpecMaxPoints)
      return InvalidArgument("point_count " + std::to_string(point_count) + " is not in 1..2^24");
    ClearGoal(o);
    o.options.target_points = point_count;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_point_ratio(csrbf_encode_options* options, double ratio) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (!(ratio > 0 && ratio <= 1)) return InvalidArgument("ratio must be in (0, 1]");
    ClearGoal(o);
    o.options.target_ratio = ratio;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_target_psnr(csrbf_encode_options* options, double db) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (!(db > 0) || !std::isfinite(db))
      return InvalidArgument("target PSNR must be finite and > 0");
    ClearGoal(o);
    o.target_psnr_db = db;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_target_size(csrbf_encode_options* options, uint64_t bytes) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (bytes == 0) return InvalidArgument("target size must be > 0 bytes");
    ClearGoal(o);
    o.target_bytes = bytes;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_all_points(csrbf_encode_options* options) {
  return Setter(options, [&](csrbf_encode_options& o) {
    ClearGoal(o);
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_kernel(csrbf_encode_options* options, csrbf_kernel kernel) {
  const int k = csrbf::capi::EnumValue(kernel);
  return Setter(options, [&](csrbf_encode_options& o) {
    if (k < CSRBF_KERNEL_C0 || k > CSRBF_KERNEL_C6)
      return InvalidArgument("kernel " + std::to_string(k) + " is not one of C0..C6");
    o.options.kernel = csrbf::Kernel(k);
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_position_bits(csrbf_encode_options* options, int bits) {
  return SetBits(options, bits, csrbf::kSpecMinPositionBits, csrbf::kSpecMaxPositionBits,
                 &csrbf::EncodeOptions::position_bits, "position bits");
}

csrbf_status csrbf_encode_options_set_normal_bits(csrbf_encode_options* options, int bits) {
  return SetBits(options, bits, csrbf::kSpecMinNormalBits, csrbf::kSpecMaxNormalBits,
                 &csrbf::EncodeOptions::normal_bits, "normal bits");
}

csrbf_status csrbf_encode_options_set_coefficients(csrbf_encode_options* options,
                                                   csrbf_coefficient_mode mode, int bits) {
  const int m = csrbf::capi::EnumValue(mode);
  return Setter(options, [&](csrbf_encode_options& o) {
    if (m < CSRBF_COEF_LOSSLESS_PPM || m > CSRBF_COEF_LOSSY_ADAPTIVE)
      return InvalidArgument("coefficient mode " + std::to_string(m) + " is unknown");
    const csrbf::CoefficientCoding coding{csrbf::CoefficientMode(m), bits, 0};
    CSRBF_RETURN_IF_ERROR(csrbf::ValidateCoefficientCoding(coding));
    o.options.coefficients = coding;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_fit(csrbf_encode_options* options, csrbf_fit fit) {
  const int f = csrbf::capi::EnumValue(fit);
  return Setter(options, [&](csrbf_encode_options& o) {
    if (f != CSRBF_FIT_INTERPOLATE && f != CSRBF_FIT_LEAST_SQUARES && f != CSRBF_FIT_AUTOMATIC)
      return InvalidArgument("fit " + std::to_string(f) +
                             " is not interpolate (0), least squares (1) or automatic (2)");
    o.options.fit = f == CSRBF_FIT_LEAST_SQUARES ? csrbf::FitMethod::kLeastSquares
                    : f == CSRBF_FIT_INTERPOLATE ? csrbf::FitMethod::kInterpolate
                                                 : csrbf::FitMethod::kAutomatic;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_least_squares_weight(csrbf_encode_options* options,
                                                           double weight) {
  return Setter(options, [&](csrbf_encode_options& o) {
    if (!(std::isfinite(weight) && weight > 0))
      return InvalidArgument("least-squares weight " + std::to_string(weight) +
                             " is not finite and > 0");
    o.options.least_squares.center_weight = weight;
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_encode_options_set_measure_quality(csrbf_encode_options* options, int on) {
  return Setter(options, [&](csrbf_encode_options& o) {
    o.options.measure_quality = on != 0;
    return csrbf::Status::Ok();
  });
}

void csrbf_encode_options_free(csrbf_encode_options* options) { delete options; }

}  // extern "C"
