// spec §9: the NORM stream, encoding half (the shared models are in
// codec/geom/normal_model.h).
#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "codec/entropy/encode/range_encoder.h"
#include "codec/geom/normal_model.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"
#include "csrbf/normal_coder.h"
#include "format/api_guard.h"

namespace csrbf {
namespace geom {

// The mirrors of ResidualModel::Decode and PredictedCoder::DecodeResidual
// (codec/geom/normal_model.h, spec §9.4.3).
inline void ResidualModel::Encode(RangeEncoder& enc, int ctx, int32_t r) {
  enc.EncodeBit(zero_[ctx], r != 0);
  if (r == 0) return;
  enc.EncodeBit(sign_[ctx], r < 0);
  const uint32_t m = static_cast<uint32_t>(r < 0 ? -r : r);
  const int e = std::bit_width(m) - 1;
  for (int i = 0; i < e; ++i) enc.EncodeBit(exp_[ctx][i], 1);
  if (e < kMaxExp) enc.EncodeBit(exp_[ctx][e], 0);
  for (int i = e - 1; i >= 0; --i) enc.EncodeBit(mant_[e][std::min(i, 3)], (m >> i) & 1);
}

inline void PredictedCoder::EncodeResidual(RangeEncoder& enc, size_t i, int flip, int32_t rs,
                                          int32_t rt) {
  enc.EncodeBit(flip_, flip);
  rs_.Encode(enc, MagnitudeBucket(ctx_mag_), rs);
  const uint32_t ars = static_cast<uint32_t>(std::abs(rs));
  rt_.Encode(enc, MagnitudeBucket(std::max(ars, ctx_mag_ >> 1)), rt);
  mags_[i] = ars + static_cast<uint32_t>(std::abs(rt));
}

}  // namespace geom

namespace {

using geom::CellNormal;
using geom::Frame;
using geom::MakeFrame;
using geom::Negate;
using geom::PaperDequantize;
using geom::PredictedCoder;
using geom::UIntModel;

// spec §9.2: per-component scalar quantization.
void PaperQuantize(const Vec3& n, int bits, uint32_t q[3]) {
  const double len = Norm(n);
  const int64_t k = (int64_t{1} << bits) - 1;
  for (int a = 0; a < 3; ++a) {
    const double c = len > 0 && std::isfinite(len) ? n[a] / len : (a == 2 ? 1.0 : 0.0);
    int64_t v = std::llround((c + 1) * 0.5 * static_cast<double>(k));
    q[a] = static_cast<uint32_t>(v < 0 ? 0 : (v > k ? k : v));
  }
}

// Encoder: the residual cell of unit n in frame f (n . p >= 0), the best by
// angle among the rounded stereographic coordinates and their 8 neighbours.
void QuantizeResidual(const Frame& f, const Vec3& n, int64_t m, int64_t* rs, int64_t* rt) {
  const double lx = Dot(n, f.t1), ly = Dot(n, f.t2), lz = std::max(0.0, Dot(n, f.p));
  auto to_grid = [m](double v) {
    const int64_t q = std::llround(v * static_cast<double>(m));
    return q < -m ? -m : (q > m ? m : q);
  };
  const int64_t s0 = to_grid(lx / (1 + lz)), t0 = to_grid(ly / (1 + lz));
  *rs = s0;
  *rt = t0;
  double best = Dot(n, CellNormal(f, s0, t0, m));
  for (int64_t ds = -1; ds <= 1; ++ds) {
    for (int64_t dt = -1; dt <= 1; ++dt) {
      const int64_t s = s0 + ds, t = t0 + dt;
      if ((ds == 0 && dt == 0) || s < -m || s > m || t < -m || t > m) continue;
      const double d = Dot(n, CellNormal(f, s, t, m));
      if (d > best) {
        best = d;
        *rs = s;
        *rt = t;
      }
    }
  }
}

}  // namespace

namespace {

Result<Bytes> EncodeNormalsUnguarded(NormalScheme s, int bits, std::span<const Vec3> positions,
                            std::span<const Vec3> normals, std::vector<Vec3>* decoded, int fine) {
  CSRBF_RETURN_IF_ERROR(geom::CheckNormalArgs(bits, normals.size()));
  if (fine < 0 || fine > kMaxNormalFine || (fine != 0 && s != NormalScheme::kPredicted)) {
    return Status(ErrorCode::kInvalidArgument,
                  "EncodeNormals: fine step " + std::to_string(fine) +
                      " (0..7, and nonzero only for the predicted scheme)");
  }
  CSRBF_RETURN_IF_ERROR(geom::CheckNormalPositions(positions));
  if (positions.size() != normals.size()) {
    return Status(ErrorCode::kInvalidArgument, "EncodeNormals: positions and normals differ in size");
  }
  const size_t n = normals.size();
  std::vector<Vec3> out(n);
  RangeEncoder enc;
  if (s == NormalScheme::kPaper) {
    UIntModel m[3] = {UIntModel(bits), UIntModel(bits), UIntModel(bits)};
    for (size_t i = 0; i < n; ++i) {
      uint32_t q[3];
      PaperQuantize(normals[i], bits, q);
      for (int a = 0; a < 3; ++a) m[a].Encode(enc, q[a]);
      out[i] = PaperDequantize(q, bits);
    }
  } else if (s == NormalScheme::kOctahedral) {
    UIntModel ms(bits), mt(bits);
    for (size_t i = 0; i < n; ++i) {
      const OctCell c = OctahedralQuantize(normals[i], bits);
      ms.Encode(enc, c.s);
      mt.Encode(enc, c.t);
      out[i] = OctahedralDequantize(c, bits);
    }
  } else if (s == NormalScheme::kPredicted) {
    enc.EncodeBits(static_cast<uint32_t>(fine), 3);  // spec §9.4
    PredictedCoder coder(positions, bits, fine);
    const int64_t m = coder.grid();
    for (size_t i = 0; i < n; ++i) {
      const Vec3 p = coder.Predict(out, i);
      const double l2 = Dot(normals[i], normals[i]);
      // A zero or non-finite input normal is coded as the prediction.
      const Vec3 unit = l2 > 0 && std::isfinite(l2) ? geom::NormalizeVector(normals[i]) : p;
      const int flip = Dot(unit, p) < 0;
      const Frame f = MakeFrame(flip ? Negate(p) : p);
      int64_t rs = 0, rt = 0;
      QuantizeResidual(f, unit, m, &rs, &rt);
      coder.EncodeResidual(enc, i, flip, static_cast<int32_t>(rs), static_cast<int32_t>(rt));
      out[i] = CellNormal(f, rs, rt, m);
    }
  } else {
    return Status(ErrorCode::kInvalidArgument, "EncodeNormals: unknown scheme");
  }
  Bytes bytes = enc.Finish();
  geom::PadToMinimum(&bytes, n);
  if (decoded) *decoded = std::move(out);
  return bytes;
}

}  // namespace

Result<Bytes> EncodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                            std::span<const Vec3> normals, std::vector<Vec3>* decoded, int fine) {
  return GuardApi("EncodeNormals", [&] { return EncodeNormalsUnguarded(s, bits, positions, normals, decoded, fine); });
}

}  // namespace csrbf
