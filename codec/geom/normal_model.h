// The NORM stream's shared definitions (spec §9): dequantization, the
// prediction, the frame, the residual cells and models, and the argument
// checks. The decoder (codec/geom/normal_coder.cc) and the encoder
// (codec/geom/encode/normal_encoder.cc) make the same calls in the same order,
// so each model declares its Encode and Decode side by side; the Encode
// halves are defined in the encoder's file.
#ifndef CSRBF_CODEC_GEOM_NORMAL_MODEL_H_
#define CSRBF_CODEC_GEOM_NORMAL_MODEL_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/entropy/range_decoder.h"
#include "codec/geom/normal_math.h"
#include "codec/geom/normal_neighbours.h"
#include "csrbf/limits.h"
#include "csrbf/normal_coder.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::geom {

// ---- spec §9.2: per-component scalar quantization ----

inline Vec3 PaperDequantize(const uint32_t q[3], int bits) {
  const int64_t k = (int64_t{1} << bits) - 1;
  return NormalizeIntegerVector(2 * int64_t{q[0]} - k, 2 * int64_t{q[1]} - k,
                                2 * int64_t{q[2]} - k);
}

// ---- spec §9.4: prediction, frame and residual model ----

// spec §9.4.1. Measured on the bunny subsamples (1k / 4k / 10k points, B = 8),
// against the session-1 predictor that searched windows of the decoded order:
// exact nearest neighbours save 0.5-0.8 bits per normal; 6 plane neighbours
// beat 4, 5, 8 and 12 at 10k and tie at 1k / 4k; the normal sum of 4 causal
// neighbours beats 2 and 8; a third inverse-iteration step and a term pulling
// the plane normal towards the neighbours' normals changed nothing.
inline constexpr int kNeighbours = 8;        // row length of the neighbour table
inline constexpr int kCausalNeighbours = 4;  // decoded normals summed for P0
inline constexpr int kPlaneNeighbours = 6;   // positions in the plane fit
inline constexpr int kPlaneIterations = 2;

struct Causal {
  uint32_t j[kCausalNeighbours];
  int count = 0;
};

// The first kCausalNeighbours entries of the row with j < i, in row order.
inline Causal CausalNeighbours(const uint32_t* row, size_t i) {
  Causal c;
  for (int k = 0; k < kNeighbours && c.count < kCausalNeighbours; ++k) {
    if (row[k] == kNoNeighbour) break;
    if (row[k] < i) c.j[c.count++] = row[k];
  }
  return c;
}

// spec §9.4.1, first stage.
inline Vec3 PredictFromNormals(const Causal& c, const std::vector<Vec3>& decoded, size_t i) {
  if (c.count == 0) return i > 0 ? decoded[i - 1] : Vec3{0, 0, 1};
  Vec3 sum{0, 0, 0};
  for (int k = 0; k < c.count; ++k) sum = sum + decoded[c.j[k]];
  const double l2 = (sum.x * sum.x + sum.y * sum.y) + sum.z * sum.z;
  if (!(l2 > 1e-12)) return {0, 0, 1};
  return NormalizeVector(sum);
}

// spec §9.4.1, second stage: the plane through p_i and its nearest positions.
// The covariance A of the offsets gives, by two steps of inverse iteration
// from P0, x = adj(A) * (adj(A) * P0), a vector turned towards A's smallest
// eigenvector (the plane normal) on P0's side (adj(A) is PSD).
inline Vec3 RefineWithPlane(std::span<const Vec3> positions, size_t i, const uint32_t* row, const Vec3& p0) {
  int kn = 0;
  while (kn < kPlaneNeighbours && row[kn] != kNoNeighbour) ++kn;
  if (kn < 2) return p0;
  Vec3 mean{0, 0, 0};
  for (int k = 0; k < kn; ++k) mean = mean + (positions[row[k]] - positions[i]);
  const double inv = 1.0 / static_cast<double>(kn + 1);
  mean = inv * mean;
  double a[3][3] = {};
  auto accumulate = [&](const Vec3& q) {
    const double e[3] = {q.x - mean.x, q.y - mean.y, q.z - mean.z};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a[r][c] = a[r][c] + e[r] * e[c];
  };
  accumulate({0, 0, 0});
  for (int k = 0; k < kn; ++k) accumulate(positions[row[k]] - positions[i]);
  // adj(A) * v with the symmetric adjugate's entries written out.
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[0][2] * a[2][1] - a[0][1] * a[2][2];
  const double c02 = a[0][1] * a[1][2] - a[0][2] * a[1][1];
  const double c11 = a[0][0] * a[2][2] - a[0][2] * a[2][0];
  const double c12 = a[0][2] * a[1][0] - a[0][0] * a[1][2];
  const double c22 = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  auto apply = [&](const Vec3& v) {
    return Vec3{(c00 * v.x + c01 * v.y) + c02 * v.z, (c01 * v.x + c11 * v.y) + c12 * v.z,
                (c02 * v.x + c12 * v.y) + c22 * v.z};
  };
  Vec3 x = apply(p0);
  for (int it = 1; it < kPlaneIterations; ++it) {
    const double m = std::max({std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    if (!(m > 0) || !std::isfinite(m)) return p0;
    x = apply((1.0 / m) * x);
  }
  const double l2 = (x.x * x.x + x.y * x.y) + x.z * x.z;
  if (!(l2 > 0) || !std::isfinite(l2)) return p0;
  return NormalizeVector(x);
}

// spec §9.4.2: orthonormal frame (t1, t2, p) around the unit vector p
// (Duff et al. 2017), each operation in the order written.
struct Frame {
  Vec3 t1, t2, p;
};
inline Frame MakeFrame(const Vec3& p) {
  const double sign = std::copysign(1.0, p.z);
  const double a = -1.0 / (sign + p.z);
  const double b = p.x * p.y * a;
  Frame f;
  f.t1 = {1.0 + sign * p.x * p.x * a, sign * b, -sign * p.x};
  f.t2 = {b, sign + p.y * p.y * a, -p.y};
  f.p = p;
  return f;
}

// spec §9.4.3: the decoded normal of residual cell (rs, rt), |rs|, |rt| <= m:
// the inverse stereographic map of (rs, rt) / m, scaled to integers
// (2 rs m, 2 rt m, m^2 - rs^2 - rt^2), all exact in binary64 (< 2^35), then
// g_a = (X * t1_a + Y * t2_a) + Z * p_a, normalized.
inline Vec3 CellNormal(const Frame& f, int64_t rs, int64_t rt, int64_t m) {
  const double x = static_cast<double>(2 * rs * m), y = static_cast<double>(2 * rt * m);
  const double z = static_cast<double>(m * m - rs * rs - rt * rt);
  Vec3 g;
  for (int a = 0; a < 3; ++a) g[a] = (x * f.t1[a] + y * f.t2[a]) + z * f.p[a];
  return NormalizeVector(g);
}

inline int MagnitudeBucket(uint32_t m) { return m == 0 ? 0 : m <= 2 ? 1 : m <= 6 ? 2 : m <= 14 ? 3 : 4; }

// spec §9.4.3: a signed residual r, |r| <= M < 2^17: zero flag, sign, then
// e = floor(log2(|r|)) in unary and the e bits below the leading one.
class ResidualModel {
 public:
  static constexpr int kContexts = 5;
  static constexpr int kMaxExp = 16;

  // Defined on the encoder side (codec/geom/encode/normal_encoder.cc).
  void Encode(RangeEncoder& enc, int ctx, int32_t r);
  int32_t Decode(RangeDecoder& dec, int ctx) {
    if (!dec.DecodeBit(zero_[ctx])) return 0;
    const int neg = dec.DecodeBit(sign_[ctx]);
    int e = 0;
    while (e < kMaxExp && dec.DecodeBit(exp_[ctx][e])) ++e;
    uint32_t m = 1;
    for (int i = e - 1; i >= 0; --i) m = dec.DecodeNextBit(m, mant_[e][std::min(i, 3)]);
    return neg ? -static_cast<int32_t>(m) : static_cast<int32_t>(m);
  }

 private:
  BinaryModel zero_[kContexts], sign_[kContexts];
  BinaryModel exp_[kContexts][kMaxExp + 1];
  BinaryModel mant_[kMaxExp + 1][4];
};

// Shared state of the predicted coder: both sides make the same calls in the
// same order (spec §9.4).
class PredictedCoder {
 public:
  PredictedCoder(std::span<const Vec3> positions, int bits, int fine)
      : positions_(positions),
        m_(PredictedGridSize(bits, fine)),
        rows_(NearestNeighbours(positions, kNeighbours)),
        mags_(positions.size()) {}

  int64_t grid() const { return m_; }

  // spec §9.4.1-§9.4.2: the prediction P of point i and the contexts.
  Vec3 Predict(const std::vector<Vec3>& decoded, size_t i) {
    const uint32_t* row = &rows_[i * kNeighbours];
    const Causal c = CausalNeighbours(row, i);
    if (c.count == 0) {
      ctx_mag_ = i > 0 ? mags_[i - 1] : 0;
    } else {
      uint32_t sum = 0;
      for (int k = 0; k < c.count; ++k) sum += mags_[c.j[k]];
      ctx_mag_ = (sum + static_cast<uint32_t>(c.count) / 2) / static_cast<uint32_t>(c.count);
    }
    return RefineWithPlane(positions_, i, row, PredictFromNormals(c, decoded, i));
  }

  // Defined on the encoder side (codec/geom/encode/normal_encoder.cc).
  void EncodeResidual(RangeEncoder& enc, size_t i, int flip, int32_t rs, int32_t rt);
  // False when a residual is outside [-M, M] (kCorrupt).
  bool DecodeResidual(RangeDecoder& dec, size_t i, int* flip, int32_t* rs, int32_t* rt) {
    *flip = dec.DecodeBit(flip_);
    *rs = rs_.Decode(dec, MagnitudeBucket(ctx_mag_));
    const uint32_t ars = static_cast<uint32_t>(std::abs(*rs));
    *rt = rt_.Decode(dec, MagnitudeBucket(std::max(ars, ctx_mag_ >> 1)));
    const uint32_t art = static_cast<uint32_t>(std::abs(*rt));
    mags_[i] = ars + art;
    return ars <= m_ && art <= m_;
  }

 private:
  std::span<const Vec3> positions_;
  uint32_t m_;
  std::vector<uint32_t> rows_;
  std::vector<uint32_t> mags_;  // |r_s| + |r_t| per decoded point
  uint32_t ctx_mag_ = 0;
  BinaryModel flip_;
  ResidualModel rs_, rt_;
};

inline Vec3 Negate(const Vec3& v) { return {-v.x, -v.y, -v.z}; }

inline Status CheckNormalArgs(int bits, size_t n) {
  if (bits < kSpecMinNormalBits || bits > kSpecMaxNormalBits) {
    return Status(ErrorCode::kInvalidArgument, "normal bits " + std::to_string(bits) + " not in 2..16");
  }
  if (n > kSpecMaxPoints) return Status(ErrorCode::kInvalidArgument, "more than 2^24 normals");
  return Status::Ok();
}

// The neighbour search (spec §9.4.1) orders distances: no NaN may enter it.
inline Status CheckNormalPositions(std::span<const Vec3> positions) {
  for (const Vec3& p : positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return Status(ErrorCode::kInvalidArgument, "normal coder: positions must be finite");
    }
  }
  return Status::Ok();
}

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_NORMAL_MODEL_H_
