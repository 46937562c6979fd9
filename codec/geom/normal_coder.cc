// spec §9: the NORM stream, decoding half. One range-coded stream (spec §6)
// per chunk; the models both halves share are in codec/geom/normal_model.h.
#include "csrbf/normal_coder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "codec/entropy/range_decoder.h"
#include "codec/geom/normal_model.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "format/api_guard.h"

namespace csrbf {

uint32_t PredictedGridSize(int bits, int fine) {
  // spec §9.4: round(2^16 * 2^(F/8)) for F = 0..7.
  static constexpr uint64_t kStep[kMaxNormalFine + 1] = {65536, 71468, 77936, 84990,
                                                         92682, 101070, 110218, 120194};
  const uint64_t b = static_cast<uint64_t>(std::clamp(bits, kSpecMinNormalBits, kSpecMaxNormalBits));
  const uint64_t f = static_cast<uint64_t>(std::clamp(fine, 0, kMaxNormalFine));
  return static_cast<uint32_t>((((uint64_t{1} << b) - 2) * kStep[f] + (1u << 15)) >> 16);
}

double PredictedErrorBound(int bits, int fine) {
  return std::sqrt(2.0) / static_cast<double>(PredictedGridSize(bits, fine));
}

namespace {

Result<std::vector<Vec3>> DecodeNormalsUnguarded(NormalScheme s, int bits, std::span<const Vec3> positions,
                                        ByteView payload, uint64_t payload_offset) {
  CSRBF_RETURN_IF_ERROR(geom::CheckNormalArgs(bits, positions.size()));
  CSRBF_RETURN_IF_ERROR(geom::CheckNormalPositions(positions));
  const size_t n = positions.size();
  CSRBF_RETURN_IF_ERROR(geom::CheckMinimumPayload(payload, n, payload_offset, "NORM"));
  RangeDecoder dec(payload, payload_offset, "NORM payload");
  std::vector<Vec3> out(n);
  const uint32_t max_cell = (1u << bits) - 2;
  if (s == NormalScheme::kPaper) {
    geom::UIntModel m[3] = {geom::UIntModel(bits), geom::UIntModel(bits), geom::UIntModel(bits)};
    for (size_t i = 0; i < n && dec.ok(); ++i) {
      uint32_t q[3];
      for (int a = 0; a < 3; ++a) q[a] = m[a].Decode(dec);
      out[i] = geom::PaperDequantize(q, bits);
    }
  } else if (s == NormalScheme::kOctahedral) {
    geom::UIntModel ms(bits), mt(bits);
    for (size_t i = 0; i < n && dec.ok(); ++i) {
      OctCell c{ms.Decode(dec), 0};
      c.t = mt.Decode(dec);
      if (c.s > max_cell || c.t > max_cell) {
        return Status(ErrorCode::kCorrupt, "NORM payload: octahedral coordinate above 2^bits - 2",
                      payload_offset + std::min<uint64_t>(dec.bytes_consumed(), payload.size()));
      }
      out[i] = OctahedralDequantize(c, bits);
    }
  } else if (s == NormalScheme::kPredicted) {
    const int fine = static_cast<int>(dec.DecodeBits(3));  // spec §9.4
    geom::PredictedCoder coder(positions, bits, fine);
    const int64_t m = coder.grid();
    for (size_t i = 0; i < n && dec.ok(); ++i) {
      const Vec3 p = coder.Predict(out, i);
      int flip = 0;
      int32_t rs = 0, rt = 0;
      if (!coder.DecodeResidual(dec, i, &flip, &rs, &rt)) {
        return Status(ErrorCode::kCorrupt, "NORM payload: residual outside [-M, M] (spec §9.4.3)",
                      payload_offset + std::min<uint64_t>(dec.bytes_consumed(), payload.size()));
      }
      out[i] = geom::CellNormal(geom::MakeFrame(flip ? geom::Negate(p) : p), rs, rt, m);
    }
  } else {
    return Status(ErrorCode::kUnsupportedFeature, "NORM: unknown normal scheme", payload_offset);
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

}  // namespace

Result<std::vector<Vec3>> DecodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                                        ByteView payload, uint64_t payload_offset) {
  return GuardApi("DecodeNormals", [&] { return DecodeNormalsUnguarded(s, bits, positions, payload, payload_offset); });
}

}  // namespace csrbf
