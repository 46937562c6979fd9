#include "csrbf/header.h"
#include "format/api_guard.h"

#include <cmath>
#include <string>

namespace csrbf {

std::string_view KernelName(Kernel k) {
  switch (k) {
    case Kernel::kC0: return "c0";
    case Kernel::kC2: return "c2";
    case Kernel::kC4: return "c4";
    case Kernel::kC6: return "c6";
  }
  return "unknown";
}

std::string_view CoefficientModeName(CoefficientMode m) {
  switch (m) {
    case CoefficientMode::kLosslessPpm: return "lossless-ppm";
    case CoefficientMode::kLosslessZstd: return "lossless-zstd";
    case CoefficientMode::kLossyUniform: return "lossy-uniform";
    case CoefficientMode::kLossyAdaptive: return "lossy-adaptive";
    case CoefficientMode::kPredicted: return "predicted";
  }
  return "unknown";
}

namespace {

// Bits of required_features defined by format 1.0: none (spec §4.2).
constexpr uint32_t kKnownRequiredFeatures = 0;

// Offsets of the fields within the HEAD payload, for error positions (spec §4.1).
enum FieldOffset : uint64_t {
  kOffRequired = 0, kOffOptional = 4, kOffPoints = 8, kOffCenters = 12, kOffKernel = 16,
  kOffPositionScheme = 17, kOffPositionBits = 18, kOffNormalScheme = 19, kOffNormalBits = 20,
  kOffCoefMode = 21, kOffCoefBits = 22, kOffPpmOrder = 23, kOffOffsurface = 24,
  kOffReserved = 25, kOffSigma = 32, kOffDelta = 40, kOffBboxMin = 48, kOffBboxExtent = 72,
};

uint64_t At(uint64_t base, uint64_t field) {
  return base == Status::kNoOffset ? base : base + field;
}

Status Bad(ErrorCode code, uint64_t base, uint64_t field, const std::string& msg) {
  return Status(code, "HEAD: " + msg, At(base, field));
}

std::string Str(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

// spec §4.3: the checks, in the order a conforming decoder makes them.
Status ValidateHeader(const Header& h, const Limits& limits, uint64_t base) {
  if (h.required_features & ~kKnownRequiredFeatures) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", h.required_features & ~kKnownRequiredFeatures);
    return Bad(ErrorCode::kUnsupportedFeature, base, kOffRequired,
               std::string("unknown required feature bits ") + hex);
  }
  if (h.point_count == 0)
    return Bad(ErrorCode::kCorrupt, base, kOffPoints, "point_count is 0 (a file holds at least one point)");
  if (h.point_count > kSpecMaxPoints)
    return Bad(ErrorCode::kLimitExceeded, base, kOffPoints,
               "point_count " + std::to_string(h.point_count) + " exceeds the format maximum " +
                   std::to_string(kSpecMaxPoints));
  if (h.point_count > limits.max_points)
    return Bad(ErrorCode::kLimitExceeded, base, kOffPoints,
               "point_count " + std::to_string(h.point_count) + " exceeds the decoder limit " +
                   std::to_string(limits.max_points));
  if (uint64_t{h.center_count} != 2 * uint64_t{h.point_count})
    return Bad(ErrorCode::kCorrupt, base, kOffCenters,
               "center_count " + std::to_string(h.center_count) + " is not 2 x point_count " +
                   std::to_string(h.point_count));
  if (uint8_t(h.kernel) > uint8_t(Kernel::kC6))
    return Bad(ErrorCode::kUnsupportedFeature, base, kOffKernel,
               "unknown kernel " + std::to_string(int(h.kernel)));
  if (uint8_t(h.position_scheme) > uint8_t(PositionScheme::kSet))
    return Bad(ErrorCode::kUnsupportedFeature, base, kOffPositionScheme,
               "unknown position_scheme " + std::to_string(int(h.position_scheme)));
  if (h.position_bits < kSpecMinPositionBits || h.position_bits > kSpecMaxPositionBits)
    return Bad(ErrorCode::kCorrupt, base, kOffPositionBits,
               "position_bits " + std::to_string(h.position_bits) + " outside 1..24");
  // A set has no duplicates, so it cannot hold more points than the grid has
  // cells; the paper scheme merges duplicates too (spec §8).
  if (3 * h.position_bits < 32 && uint64_t{h.point_count} > (uint64_t{1} << (3 * h.position_bits)))
    return Bad(ErrorCode::kCorrupt, base, kOffPoints,
               "point_count " + std::to_string(h.point_count) + " exceeds the " +
                   std::to_string(uint64_t{1} << (3 * h.position_bits)) + " cells of the grid");
  if (uint8_t(h.normal_scheme) > uint8_t(NormalScheme::kPredicted))
    return Bad(ErrorCode::kUnsupportedFeature, base, kOffNormalScheme,
               "unknown normal_scheme " + std::to_string(int(h.normal_scheme)));
  if (h.normal_bits < kSpecMinNormalBits || h.normal_bits > kSpecMaxNormalBits)
    return Bad(ErrorCode::kCorrupt, base, kOffNormalBits,
               "normal_bits " + std::to_string(h.normal_bits) + " outside 2..16");
  switch (h.coefficient_mode) {
    case CoefficientMode::kLosslessPpm:
      if (h.coefficient_bits != 0)
        return Bad(ErrorCode::kCorrupt, base, kOffCoefBits, "coefficient_bits must be 0 in a lossless mode");
      if (h.ppm_order > kSpecMaxPpmOrder)
        return Bad(ErrorCode::kCorrupt, base, kOffPpmOrder,
                   "ppm_order " + std::to_string(h.ppm_order) + " outside 0..8");
      break;
    case CoefficientMode::kLosslessZstd:
    case CoefficientMode::kPredicted:
      if (h.coefficient_bits != 0)
        return Bad(ErrorCode::kCorrupt, base, kOffCoefBits,
                   "coefficient_bits must be 0 in the lossless and predicted modes");
      if (h.ppm_order != 0)
        return Bad(ErrorCode::kCorrupt, base, kOffPpmOrder, "ppm_order must be 0 outside lossless-ppm");
      break;
    case CoefficientMode::kLossyUniform:
    case CoefficientMode::kLossyAdaptive:
      if (h.coefficient_bits < kSpecMinCoefficientBits || h.coefficient_bits > kSpecMaxCoefficientBits)
        return Bad(ErrorCode::kCorrupt, base, kOffCoefBits,
                   "coefficient_bits " + std::to_string(h.coefficient_bits) + " outside 2..24");
      if (h.ppm_order != 0)
        return Bad(ErrorCode::kCorrupt, base, kOffPpmOrder, "ppm_order must be 0 outside lossless-ppm");
      break;
    default:
      return Bad(ErrorCode::kUnsupportedFeature, base, kOffCoefMode,
                 "unknown coefficient_mode " + std::to_string(int(h.coefficient_mode)));
  }
  if (uint8_t(h.offsurface_rule) > uint8_t(OffSurfaceRule::kHalvings))
    return Bad(ErrorCode::kUnsupportedFeature, base, kOffOffsurface,
               "unknown offsurface_rule " + std::to_string(int(h.offsurface_rule)));
  if (!std::isfinite(h.sigma) || !(h.sigma > 0))
    return Bad(ErrorCode::kCorrupt, base, kOffSigma, "sigma " + Str(h.sigma) + " is not finite and > 0");
  if (!(h.sigma <= kSpecMaxMagnitude))
    return Bad(ErrorCode::kCorrupt, base, kOffSigma, "sigma " + Str(h.sigma) + " exceeds 2^64");
  if (!std::isfinite(h.delta) || !(h.delta > 0) || !(h.delta < h.sigma))
    return Bad(ErrorCode::kCorrupt, base, kOffDelta,
               "delta " + Str(h.delta) + " is not finite with 0 < delta < sigma");
  for (int a = 0; a < 3; ++a) {
    // Axis a's double sits 8 a bytes into each box field (a is 0..2).
    const uint64_t min_at = kOffBboxMin + 8 * static_cast<uint64_t>(a);
    const uint64_t extent_at = kOffBboxExtent + 8 * static_cast<uint64_t>(a);
    if (!std::isfinite(h.bbox_min[a]))
      return Bad(ErrorCode::kCorrupt, base, min_at, "bbox_min is not finite");
    if (!std::isfinite(h.bbox_extent[a]) || !(h.bbox_extent[a] >= 0))
      return Bad(ErrorCode::kCorrupt, base, extent_at, "bbox_extent is not finite and >= 0");
    if (!std::isfinite(h.bbox_min[a] + h.bbox_extent[a]))
      return Bad(ErrorCode::kCorrupt, base, extent_at, "bbox_min + bbox_extent overflows");
    if (!(std::fabs(h.bbox_min[a]) <= kSpecMaxMagnitude))
      return Bad(ErrorCode::kCorrupt, base, min_at,
                 "bbox_min " + Str(h.bbox_min[a]) + " exceeds 2^64 in magnitude");
    if (!(std::fabs(h.bbox_min[a] + h.bbox_extent[a]) <= kSpecMaxMagnitude))
      return Bad(ErrorCode::kCorrupt, base, extent_at,
                 "bbox_min + bbox_extent " + Str(h.bbox_min[a] + h.bbox_extent[a]) +
                     " exceeds 2^64 in magnitude");
  }
  return Status::Ok();
}

// spec §4.1
namespace {

Result<Header> ParseHeaderUnguarded(ByteView payload, uint16_t format_minor, const Limits& limits,
                           uint64_t payload_offset) {
  if (payload.size() < kHeaderPayloadSizeV1)
    return Status(ErrorCode::kCorrupt,
                  "HEAD: payload is " + std::to_string(payload.size()) + " bytes, format 1 needs 96",
                  payload_offset);
  if (payload.size() > kHeaderPayloadSizeV1 && format_minor == 0)
    return Status(ErrorCode::kCorrupt,
                  "HEAD: payload is " + std::to_string(payload.size()) +
                      " bytes; format 1.0 defines exactly 96",
                  payload_offset);
  // The size check above makes every read below succeed.
  ByteReader r(payload, payload_offset, "HEAD");
  Header h;
  h.required_features = *r.ReadU32();
  h.optional_features = *r.ReadU32();
  h.point_count = *r.ReadU32();
  h.center_count = *r.ReadU32();
  h.kernel = Kernel(*r.ReadU8());
  h.position_scheme = PositionScheme(*r.ReadU8());
  h.position_bits = *r.ReadU8();
  h.normal_scheme = NormalScheme(*r.ReadU8());
  h.normal_bits = *r.ReadU8();
  h.coefficient_mode = CoefficientMode(*r.ReadU8());
  h.coefficient_bits = *r.ReadU8();
  h.ppm_order = *r.ReadU8();
  h.offsurface_rule = OffSurfaceRule(*r.ReadU8());
  for (int i = 0; i < 7; ++i) {
    uint64_t at = r.offset();
    if (*r.ReadU8() != 0)
      return Status(ErrorCode::kCorrupt, "HEAD: reserved byte is not zero", at);
  }
  h.sigma = *r.ReadF64();
  h.delta = *r.ReadF64();
  for (int a = 0; a < 3; ++a) h.bbox_min[a] = *r.ReadF64();
  for (int a = 0; a < 3; ++a) h.bbox_extent[a] = *r.ReadF64();
  CSRBF_RETURN_IF_ERROR(ValidateHeader(h, limits, payload_offset));
  return h;
}

}  // namespace

Result<Header> ParseHeader(ByteView payload, uint16_t format_minor, const Limits& limits,
                           uint64_t payload_offset) {
  return GuardApi("ParseHeader", [&] { return ParseHeaderUnguarded(payload, format_minor, limits, payload_offset); });
}

}  // namespace csrbf
