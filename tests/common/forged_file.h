// Test helper, header-only: .csrbf files forged from chosen header fields
// and geometry, with every stream coded correctly, so that the header's
// floats and the geometry (not a stream error) decide what a decoder and
// the evaluators do. Used by the hostile-geometry tests of several suites
// (issue 14); needs the geometry and coefficient coders (csrbf_geom,
// csrbf_coef) and the container (csrbf_format).
#ifndef CSRBF_TESTS_COMMON_FORGED_FILE_H_
#define CSRBF_TESTS_COMMON_FORGED_FILE_H_

#include <cstring>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/coefficient_coder.h"
#include "csrbf/container.h"
#include "csrbf/crc32c.h"
#include "csrbf/header.h"
#include "csrbf/normal_coder.h"
#include "csrbf/position_coder.h"
#include "csrbf/vec3.h"

namespace csrbf::testing {

struct ForgeSpec {
  // Every field but point_count and center_count, which follow the cells.
  Header header;
  std::vector<Cell> cells;    // distinct, each coordinate < 2^position_bits
  std::vector<Vec3> normals;  // one per cell (nonzero), in cells' order; empty: all +z
  // 2N coefficients in decoded order ([0, N) surface, [N, 2N) partners);
  // empty: +1 on the surface centers, -1 on their partners.
  std::vector<float> lambda;
  // Empty optional chunks (tag "xtra") between HEAD and POSN.
  size_t optional_chunks = 0;
};

inline void AppendRawChunk(Bytes* out, ChunkTag tag, ByteView payload) {
  uint8_t head[kChunkHeaderSize];
  StoreLE32(head, tag);
  StoreLE32(head + 4, uint32_t(payload.size()));
  uint8_t crc[kChunkTrailerSize];
  StoreLE32(crc, Crc32c(payload, Crc32c(ByteView(head, sizeof head))));
  out->insert(out->end(), head, head + sizeof head);
  out->insert(out->end(), payload.begin(), payload.end());
  out->insert(out->end(), crc, crc + sizeof crc);
}

// The file, or an empty Bytes when a coder refuses the input (the caller's
// test then fails on the empty file). The container is framed by hand, not
// by ContainerWriter, so that headers the decoder must reject can be forged.
inline Bytes ForgeFile(const ForgeSpec& s) {
  Header h = s.header;
  const uint32_t n = uint32_t(s.cells.size());
  h.point_count = n;
  h.center_count = 2 * n;
  std::vector<uint32_t> order;
  auto posn = EncodePositions(h.position_scheme, h.position_bits, s.cells, &order);
  if (!posn.ok()) return {};
  const QuantizationGrid grid{h.bbox_min, h.bbox_extent, h.position_bits};
  std::vector<Vec3> p(n), nin(n);
  for (uint32_t k = 0; k < n; ++k) {
    p[k] = DequantizePosition(s.cells[order[k]], grid);
    nin[k] = s.normals.empty() ? Vec3{0, 0, 1} : s.normals[order[k]];
  }
  auto norm = EncodeNormals(h.normal_scheme, h.normal_bits, p, nin, nullptr);
  if (!norm.ok()) return {};
  std::vector<float> lambda = s.lambda;
  if (lambda.empty()) {
    lambda.assign(size_t{2} * n, 1.0f);
    for (uint32_t i = 0; i < n; ++i) lambda[n + i] = -1.0f;
  }
  const CoefficientCoding coding{h.coefficient_mode, h.coefficient_bits, h.ppm_order};
  auto coef = EncodeCoefficients(coding, lambda, {}, nullptr);
  if (!coef.ok()) return {};

  Bytes out(kMagic.begin(), kMagic.end());
  out.push_back(uint8_t(kFormatMajor));
  out.push_back(uint8_t(kFormatMajor >> 8));
  out.push_back(uint8_t(kFormatMinor));
  out.push_back(uint8_t(kFormatMinor >> 8));
  AppendRawChunk(&out, kTagHead, SerializeHeader(h));
  for (size_t k = 0; k < s.optional_chunks; ++k) AppendRawChunk(&out, MakeTag("xtra"), {});
  auto padded = [n](Bytes b) {
    if (b.size() < MinStreamPayload(n)) b.resize(MinStreamPayload(n), 0);
    return b;
  };
  AppendRawChunk(&out, kTagPositions, padded(*posn));
  AppendRawChunk(&out, kTagNormals, padded(*norm));
  if (h.offsurface_rule == OffSurfaceRule::kHalvings)
    AppendRawChunk(&out, kTagHalvings, Bytes(MinStreamPayload(n), 0));  // all h_i = 0
  AppendRawChunk(&out, kTagCoefficients, padded(*coef));
  AppendRawChunk(&out, kTagDone, {});
  return out;
}

// A header with the library's usual choices and the given box and support.
inline Header ForgeHeader(Vec3 bbox_min, Vec3 bbox_extent, double sigma, double delta,
                          int position_bits = 12) {
  Header h;
  h.position_bits = uint8_t(position_bits);
  h.coefficient_mode = CoefficientMode::kLossyUniform;
  h.coefficient_bits = 12;
  h.sigma = sigma;
  h.delta = delta;
  h.bbox_min = bbox_min;
  h.bbox_extent = bbox_extent;
  return h;
}

// n distinct cells filling a cube of side ceil(cbrt(n)) from the origin.
inline std::vector<Cell> CubeCells(uint32_t n) {
  uint32_t side = 1;
  while (side * side * side < n) ++side;
  std::vector<Cell> cells;
  for (uint32_t i = 0; i < n; ++i) cells.push_back({i % side, (i / side) % side, i / (side * side)});
  return cells;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_COMMON_FORGED_FILE_H_
