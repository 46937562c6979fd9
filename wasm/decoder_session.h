// What the WebAssembly module does for its JavaScript API (wasm/api.js), as
// plain C++ over the library's public headers: decode a file into an
// evaluable model, describe it as csrbf-info does, mesh it within limits that
// fit a browser tab. Native code too: wasm/bench_native.cc times these same
// functions natively against the module.
#ifndef CSRBF_WASM_DECODER_SESSION_H_
#define CSRBF_WASM_DECODER_SESSION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/implicit.h"
#include "csrbf/mesh.h"
#include "csrbf/status.h"

namespace csrbf::web {

// Defaults sized for a 32-bit WebAssembly heap of at most 2 GiB. A decoded
// model costs about 250 bytes per point (points, normals, 2N centers and
// coefficients, and the evaluator's grid of them), so 2^21 points stay under
// 600 MB; a mesh costs about 100 bytes per visited cell and 60 per triangle
// (csrbf/mesh.h), so these mesh limits stay under 500 MB.
inline constexpr uint32_t kBrowserMaxPoints = uint32_t{1} << 21;
inline constexpr uint64_t kBrowserMaxMeshCells = uint64_t{1} << 21;
inline constexpr uint64_t kBrowserMaxMeshTriangles = uint64_t{1} << 22;

struct DecodedModel {
  DecodedFile file;
  Implicit f;
  std::string info_json;  // InfoJson(file)
};

// DecodeFile, then MakeImplicit; `max_points` (<= kSpecMaxPoints) bounds the
// file's point count (kLimitExceeded beyond it).
Result<DecodedModel> DecodeModel(ByteView bytes, uint32_t max_points);

// The figures of `csrbf-info --json` that need only the decoder, under the same
// keys: format_version, kernel, points, centers, sigma, delta, position_bits,
// normal_bits, position_scheme, normal_scheme, coefficient_mode,
// coefficient_bits, ppm_order, offsurface_rule, bbox_min, bbox_extent,
// file_bytes, bits_per_point, and streams (bytes and bits_per_point of each
// header, positions, normals, halvings, coefficients and meta chunk), written
// by the tools' JsonWriter, so numbers parse back exactly.
std::string InfoJson(const DecodedFile& file);

// The zero-set mesh as WebGL draws it: float32 positions and normals (3 per
// vertex) and uint32 indices (3 per triangle, counter-clockwise from outside).
struct WebMesh {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<uint32_t> indices;
};

// ExtractMesh over the model's decoded points at `resolution`, with normals
// and refined vertices, within max_cells / max_triangles (MeshOptions).
Result<WebMesh> MeshModel(const DecodedModel& model, int resolution, uint64_t max_cells,
                          uint64_t max_triangles);

}  // namespace csrbf::web

#endif  // CSRBF_WASM_DECODER_SESSION_H_
