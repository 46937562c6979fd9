// The HEAD chunk: every parameter a decoder needs before the first stream
// (spec §4). One struct, one parser, one writer, one validator, so the four
// cannot drift apart.
#ifndef CSRBF_HEADER_H_
#define CSRBF_HEADER_H_

#include <cstdint>
#include <string_view>

#include "csrbf/bytes.h"
#include "csrbf/limits.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Wendland kernel of eq. 4 (spec §4.2, §5.4). Values are the header byte.
enum class Kernel : uint8_t { kC0 = 0, kC2 = 1, kC4 = 2, kC6 = 3 };

// How POSN codes the quantized positions (spec §8).
enum class PositionScheme : uint8_t {
  kPaper = 0,  // per-coordinate adaptive arithmetic coding in the encoder's order
  kSet = 1,    // order-free set coding; the decoder's order is canonical (default)
};

// How NORM codes the normals (spec §9).
enum class NormalScheme : uint8_t {
  kPaper = 0,        // per-component scalar quantization, normal_bits per component
  kOctahedral = 1,   // octahedral map, normal_bits per octahedral coordinate
  kPredicted = 2,    // octahedral, predicted from decoded neighbours (default)
};

// How COEF codes the 2N coefficients (spec §10).
enum class CoefficientMode : uint8_t {
  kLosslessPpm = 0,     // order-k PPM over a float32 symbolization
  kLosslessZstd = 1,    // byte-plane shuffle, then zstd (fast)
  kLossyUniform = 2,    // the paper's lossy scheme: B-bit uniform quantization
  kLossyAdaptive = 3,   // B-bit quantization with context-modelled residuals
  kPredicted = 4,       // no coefficients stored: the decoder computes them (spec §10.13)
};

// Where off-surface centers go (spec §5.3).
enum class OffSurfaceRule : uint8_t {
  kUniform = 0,   // every center at distance delta along its normal
  kHalvings = 1,  // distance delta * 2^-h_i, h_i in 0..3 sent in the OFFS chunk
};

std::string_view KernelName(Kernel k);  // "c0", "c2", "c4", "c6"
std::string_view CoefficientModeName(CoefficientMode m);  // "lossless-ppm", ...

// spec §4.1. Field names are the spec's.
struct Header {
  uint32_t required_features = 0;  // unknown bit set -> kUnsupportedFeature
  uint32_t optional_features = 0;  // unknown bits ignored
  uint32_t point_count = 0;        // N, surface points
  uint32_t center_count = 0;       // M, must equal 2N in format 1
  Kernel kernel = Kernel::kC2;
  PositionScheme position_scheme = PositionScheme::kSet;
  uint8_t position_bits = 12;      // V, bits per axis
  NormalScheme normal_scheme = NormalScheme::kPredicted;
  uint8_t normal_bits = 8;         // bits per octahedral coordinate (or per component)
  CoefficientMode coefficient_mode = CoefficientMode::kLosslessPpm;
  uint8_t coefficient_bits = 0;    // B, lossy modes only; 0 otherwise
  uint8_t ppm_order = 0;           // k, kLosslessPpm only; 0 otherwise
  OffSurfaceRule offsurface_rule = OffSurfaceRule::kUniform;
  double sigma = 0;                // support radius, model units
  double delta = 0;                // off-surface distance, model units
  Vec3 bbox_min;                   // quantization box corner, model units
  Vec3 bbox_extent;                // quantization box size per axis, >= 0

  friend bool operator==(const Header&, const Header&) = default;
};

inline constexpr size_t kHeaderPayloadSizeV1 = 96;  // spec §4.1

// Every spec §4.3 rule, with the first violation as kCorrupt /
// kLimitExceeded / kUnsupportedFeature; `offset` is the absolute offset of the
// HEAD payload, used for error positions.
Status ValidateHeader(const Header& h, const Limits& limits, uint64_t offset = Status::kNoOffset);

// Serializes to the spec §4.1 layout (exactly kHeaderPayloadSizeV1 bytes).
// Encoder side: in libcsrbfcodec, not in libcsrbfcodec_dec.
Bytes SerializeHeader(const Header& h);

// Parses and validates a HEAD payload. `format_minor` is the file's minor
// version: a payload longer than 96 bytes is accepted only when it is > 0
// (spec §4.1: later minor versions append fields).
Result<Header> ParseHeader(ByteView payload, uint16_t format_minor, const Limits& limits,
                           uint64_t payload_offset = 0);

}  // namespace csrbf

#endif  // CSRBF_HEADER_H_
