// spec §9: the NORM stream. One range-coded stream (spec §6) per chunk.
#include "csrbf/normal_coder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "codec/entropy/range_coder.h"
#include "codec/geom/normal_math.h"
#include "codec/geom/stream_util.h"
#include "csrbf/limits.h"

namespace csrbf {
namespace {

using geom::UIntModel;

// ---- spec §9.2: per-component scalar quantization ----

Vec3 PaperDequantize(const uint32_t q[3], int bits) {
  const int64_t k = (int64_t{1} << bits) - 1;
  return geom::NormalizeIntegerVector(2 * int64_t{q[0]} - k, 2 * int64_t{q[1]} - k,
                                      2 * int64_t{q[2]} - k);
}

void PaperQuantize(const Vec3& n, int bits, uint32_t q[3]) {
  const double len = Norm(n);
  const int64_t k = (int64_t{1} << bits) - 1;
  for (int a = 0; a < 3; ++a) {
    const double c = len > 0 && std::isfinite(len) ? n[a] / len : (a == 2 ? 1.0 : 0.0);
    int64_t v = std::llround((c + 1) * 0.5 * static_cast<double>(k));
    q[a] = static_cast<uint32_t>(v < 0 ? 0 : (v > k ? k : v));
  }
}

// ---- spec §9.4: prediction, frame and residual model ----

constexpr int kPredictionWindow = 32;   // previous points searched
constexpr int kPredictionNeighbours = 4;

// spec §9.4.1: the normalized sum of the decoded normals of the (up to) 4
// nearest of the previous 32 points, summed in ascending index order; +z when
// there are none or the sum vanishes.
Vec3 PredictNormal(std::span<const Vec3> positions, const std::vector<Vec3>& decoded, size_t i) {
  const size_t first = i > kPredictionWindow ? i - kPredictionWindow : 0;
  struct Cand {
    double d2;
    size_t j;
  };
  Cand best[kPredictionNeighbours];
  int nbest = 0;
  for (size_t j = first; j < i; ++j) {
    const Vec3 d = positions[i] - positions[j];
    const Cand c{(d.x * d.x + d.y * d.y) + d.z * d.z, j};
    // Keep the 4 smallest (d2, then larger j first: nearer in the order).
    auto better = [](const Cand& a, const Cand& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.j > b.j); };
    int pos = nbest;
    while (pos > 0 && better(c, best[pos - 1])) --pos;
    if (pos >= kPredictionNeighbours) continue;
    for (int k = std::min(nbest, kPredictionNeighbours - 1); k > pos; --k) best[k] = best[k - 1];
    best[pos] = c;
    if (nbest < kPredictionNeighbours) ++nbest;
  }
  for (int k = 1; k < nbest; ++k) {  // ascending index order
    for (int l = k; l > 0 && best[l].j < best[l - 1].j; --l) std::swap(best[l], best[l - 1]);
  }
  Vec3 sum{0, 0, 0};
  for (int k = 0; k < nbest; ++k) sum = sum + decoded[best[k].j];
  const double l2 = (sum.x * sum.x + sum.y * sum.y) + sum.z * sum.z;
  if (!(l2 > 1e-12)) return {0, 0, 1};
  return geom::NormalizeVector(sum);
}

// spec §9.4.1 (second stage): refine the prediction with the plane through
// the nearest positions. All positions are known before any normal, so the
// candidates are the 32 points on either side of i in decoded order; the 4
// nearest, with p_i itself, give a covariance A, and two steps of inverse
// iteration from P0, x = adj(A) * (adj(A) * P0), turn P0 towards A's smallest
// eigenvector (the plane normal) and keep its side (adj(A) is PSD). Measured
// on the bunny: 0.9-1.6 bits per normal less than P0 alone; 4 neighbours beat
// 3, 6, 8, 12 and 16, and a third step changes nothing.
constexpr int kPlaneWindow = 32;
constexpr int kPlaneNeighbours = 4;
constexpr int kPlaneIterations = 2;

Vec3 RefineWithPlane(std::span<const Vec3> positions, size_t i, const Vec3& p0) {
  struct Cand {
    double d2;
    size_t j;
  };
  Cand best[kPlaneNeighbours];
  int nbest = 0;
  const size_t first = i > kPlaneWindow ? i - kPlaneWindow : 0;
  const size_t last = std::min(positions.size(), i + kPlaneWindow + 1);
  for (size_t j = first; j < last; ++j) {
    if (j == i) continue;
    const Vec3 d = positions[i] - positions[j];
    const Cand c{(d.x * d.x + d.y * d.y) + d.z * d.z, j};
    auto better = [](const Cand& a, const Cand& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.j < b.j); };
    int pos = nbest;
    while (pos > 0 && better(c, best[pos - 1])) --pos;
    if (pos >= kPlaneNeighbours) continue;
    for (int k = std::min(nbest, kPlaneNeighbours - 1); k > pos; --k) best[k] = best[k - 1];
    best[pos] = c;
    if (nbest < kPlaneNeighbours) ++nbest;
  }
  if (nbest < 2) return p0;
  // Offsets from p_i (translation does not change the plane); centroid, then
  // covariance, in ascending rank order.
  Vec3 mean{0, 0, 0};
  for (int k = 0; k < nbest; ++k) mean = mean + (positions[best[k].j] - positions[i]);
  const double inv = 1.0 / static_cast<double>(nbest + 1);
  mean = inv * mean;
  double a[3][3] = {};
  auto accumulate = [&](const Vec3& q) {
    const double e[3] = {q.x - mean.x, q.y - mean.y, q.z - mean.z};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a[r][c] = a[r][c] + e[r] * e[c];
  };
  accumulate({0, 0, 0});
  for (int k = 0; k < nbest; ++k) accumulate(positions[best[k].j] - positions[i]);
  // adj(A) * p0 with the symmetric adjugate's entries written out.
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
  return geom::NormalizeVector(x);
}

// spec §9.4.2: orthonormal frame (t1, t2, p) around the unit prediction p
// (Duff et al. 2017), each operation in the order written.
struct Frame {
  Vec3 t1, t2, p;
};
Frame MakeFrame(const Vec3& p) {
  const double sign = std::copysign(1.0, p.z);
  const double a = -1.0 / (sign + p.z);
  const double b = p.x * p.y * a;
  Frame f;
  f.t1 = {1.0 + sign * p.x * p.x * a, sign * b, -sign * p.x};
  f.t2 = {b, sign + p.y * p.y * a, -p.y};
  f.p = p;
  return f;
}
Vec3 ToLocal(const Frame& f, const Vec3& n) { return {Dot(n, f.t1), Dot(n, f.t2), Dot(n, f.p)}; }
// spec §9.4.2: g_a = (l.x * t1_a + l.y * t2_a) + l.z * p_a, then normalized.
Vec3 ToGlobal(const Frame& f, const Vec3& l) {
  Vec3 g;
  for (int a = 0; a < 3; ++a) g[a] = (l.x * f.t1[a] + l.y * f.t2[a]) + l.z * f.p[a];
  return geom::NormalizeVector(g);
}

int MagnitudeBucket(uint32_t m) { return m == 0 ? 0 : m <= 2 ? 1 : m <= 6 ? 2 : m <= 14 ? 3 : 4; }

// spec §9.4.3: a signed residual r, |r| <= c: zero flag, sign, then
// e = floor(log2(|r|)) in unary and the e bits below the leading one.
class ResidualModel {
 public:
  static constexpr int kContexts = 5;
  static constexpr int kMaxExp = 15;

  void Encode(RangeEncoder& enc, int ctx, int32_t r) {
    enc.EncodeBit(zero_[ctx], r != 0);
    if (r == 0) return;
    enc.EncodeBit(sign_[ctx], r < 0);
    const uint32_t m = static_cast<uint32_t>(r < 0 ? -r : r);
    const int e = std::bit_width(m) - 1;
    for (int i = 0; i < e; ++i) enc.EncodeBit(exp_[ctx][i], 1);
    if (e < kMaxExp) enc.EncodeBit(exp_[ctx][e], 0);
    for (int i = e - 1; i >= 0; --i) enc.EncodeBit(mant_[std::min(e, kMaxExp)][std::min(i, 3)], (m >> i) & 1);
  }
  int32_t Decode(RangeDecoder& dec, int ctx) {
    if (!dec.DecodeBit(zero_[ctx])) return 0;
    const int neg = dec.DecodeBit(sign_[ctx]);
    int e = 0;
    while (e < kMaxExp && dec.DecodeBit(exp_[ctx][e])) ++e;
    uint32_t m = 1;
    for (int i = e - 1; i >= 0; --i) m = (m << 1) | dec.DecodeBit(mant_[std::min(e, kMaxExp)][std::min(i, 3)]);
    return neg ? -static_cast<int32_t>(m) : static_cast<int32_t>(m);
  }

 private:
  BinaryModel zero_[kContexts], sign_[kContexts];
  BinaryModel exp_[kContexts][kMaxExp + 1];
  BinaryModel mant_[kMaxExp + 1][4];
};

// Shared state of the predicted coder: the same calls on both sides.
struct PredictedState {
  ResidualModel rs, rt;
  uint32_t prev_mag = 0;
};

Status CheckArgs(int bits, size_t n) {
  if (bits < kSpecMinNormalBits || bits > kSpecMaxNormalBits) {
    return Status(ErrorCode::kInvalidArgument, "normal bits " + std::to_string(bits) + " not in 2..16");
  }
  if (n > kSpecMaxPoints) return Status(ErrorCode::kInvalidArgument, "more than 2^24 normals");
  return Status::Ok();
}

}  // namespace

Result<Bytes> EncodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                            std::span<const Vec3> normals, std::vector<Vec3>* decoded) {
  CSRBF_RETURN_IF_ERROR(CheckArgs(bits, normals.size()));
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
    PredictedState st;
    const int32_t c0 = static_cast<int32_t>(((1u << bits) - 2) / 2);
    for (size_t i = 0; i < n; ++i) {
      const Frame f = MakeFrame(RefineWithPlane(positions, i, PredictNormal(positions, out, i)));
      const OctCell c = OctahedralQuantize(ToLocal(f, normals[i]), bits);
      const int32_t rs = static_cast<int32_t>(c.s) - c0, rt = static_cast<int32_t>(c.t) - c0;
      st.rs.Encode(enc, MagnitudeBucket(st.prev_mag), rs);
      const uint32_t ars = static_cast<uint32_t>(std::abs(rs)), art = static_cast<uint32_t>(std::abs(rt));
      st.rt.Encode(enc, MagnitudeBucket(ars), rt);
      st.prev_mag = ars + art;
      out[i] = ToGlobal(f, OctahedralDequantize(c, bits));
    }
  } else {
    return Status(ErrorCode::kInvalidArgument, "EncodeNormals: unknown scheme");
  }
  Bytes bytes = enc.Finish();
  geom::PadToMinimum(&bytes, n);
  if (decoded) *decoded = std::move(out);
  return bytes;
}

Result<std::vector<Vec3>> DecodeNormals(NormalScheme s, int bits, std::span<const Vec3> positions,
                                        ByteView payload, uint64_t payload_offset) {
  CSRBF_RETURN_IF_ERROR(CheckArgs(bits, positions.size()));
  const size_t n = positions.size();
  CSRBF_RETURN_IF_ERROR(geom::CheckMinimumPayload(payload, n, payload_offset, "NORM"));
  RangeDecoder dec(payload, payload_offset, "NORM payload");
  std::vector<Vec3> out(n);
  const uint32_t max_cell = (1u << bits) - 2;
  if (s == NormalScheme::kPaper) {
    UIntModel m[3] = {UIntModel(bits), UIntModel(bits), UIntModel(bits)};
    for (size_t i = 0; i < n && dec.ok(); ++i) {
      uint32_t q[3];
      for (int a = 0; a < 3; ++a) q[a] = m[a].Decode(dec);
      out[i] = PaperDequantize(q, bits);
    }
  } else if (s == NormalScheme::kOctahedral) {
    UIntModel ms(bits), mt(bits);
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
    PredictedState st;
    const int32_t c0 = static_cast<int32_t>(max_cell / 2);
    for (size_t i = 0; i < n && dec.ok(); ++i) {
      const Frame f = MakeFrame(RefineWithPlane(positions, i, PredictNormal(positions, out, i)));
      const int32_t rs = st.rs.Decode(dec, MagnitudeBucket(st.prev_mag));
      const uint32_t ars = static_cast<uint32_t>(std::abs(rs));
      const int32_t rt = st.rt.Decode(dec, MagnitudeBucket(ars));
      const uint32_t art = static_cast<uint32_t>(std::abs(rt));
      if (ars > static_cast<uint32_t>(c0) || art > static_cast<uint32_t>(c0)) {
        return Status(ErrorCode::kCorrupt, "NORM payload: residual outside the octahedral grid",
                      payload_offset + std::min<uint64_t>(dec.bytes_consumed(), payload.size()));
      }
      st.prev_mag = ars + art;
      const OctCell c{static_cast<uint32_t>(c0 + rs), static_cast<uint32_t>(c0 + rt)};
      out[i] = ToGlobal(f, OctahedralDequantize(c, bits));
    }
  } else {
    return Status(ErrorCode::kUnsupportedFeature, "NORM: unknown normal scheme", payload_offset);
  }
  CSRBF_RETURN_IF_ERROR(dec.Finish());
  return out;
}

}  // namespace csrbf
