// The C functions wasm/api.js calls. Single-threaded like the module: the
// last error is one global, read right after a call fails.
//
// Conventions: functions that can fail return 0 or the csrbf::ErrorCode value
// and leave the Status for csrbf_error_*; objects are heap pointers the
// JavaScript side frees with the matching *_free; arrays are read in place
// through the returned pointers (valid until the owning object is freed).
#include <emscripten.h>
#include <malloc.h>

#include <algorithm>
#include <cstdint>
#include <new>
#include <span>
#include <string>

#include <zstd.h>

#include "csrbf/dump.h"
#include "wasm/decoder_session.h"

namespace {

using csrbf::ErrorCode;
using csrbf::Status;
using csrbf::Vec3;
using csrbf::web::DecodedModel;
using csrbf::web::WebMesh;

// Vec3 arrays are handed to JavaScript as Float64Array views of 3 doubles each.
static_assert(sizeof(Vec3) == 3 * sizeof(double));

Status g_error;
std::string g_error_text;
std::string g_dump;

int Fail(Status s) {
  g_error = std::move(s);
  g_error_text = g_error.ToString();
  return int(g_error.code());
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE const char* csrbf_error_text() { return g_error_text.c_str(); }
EMSCRIPTEN_KEEPALIVE const char* csrbf_error_name(int code) {
  return csrbf::ErrorCodeName(ErrorCode(code)).data();  // names are string literals
}
// The byte offset of the last error, or -1.
EMSCRIPTEN_KEEPALIVE double csrbf_error_offset() {
  return g_error.has_offset() ? double(g_error.offset()) : -1.0;
}

EMSCRIPTEN_KEEPALIVE int csrbf_decode(const uint8_t* bytes, size_t size, uint32_t max_points,
                                      DecodedModel** out) {
  *out = nullptr;
  auto model = csrbf::web::DecodeModel({bytes, size}, max_points);
  if (!model.ok()) return Fail(model.status());
  *out = new DecodedModel(std::move(model).value());
  return 0;
}
EMSCRIPTEN_KEEPALIVE void csrbf_model_free(DecodedModel* m) { delete m; }

EMSCRIPTEN_KEEPALIVE uint32_t csrbf_model_points(const DecodedModel* m) {
  return uint32_t(m->file.positions.size());
}
EMSCRIPTEN_KEEPALIVE uint32_t csrbf_model_centers(const DecodedModel* m) {
  return uint32_t(m->file.centers.size());
}
EMSCRIPTEN_KEEPALIVE const double* csrbf_model_positions(const DecodedModel* m) {
  return &m->file.positions.data()->x;
}
EMSCRIPTEN_KEEPALIVE const double* csrbf_model_normals(const DecodedModel* m) {
  return &m->file.normals.data()->x;
}
EMSCRIPTEN_KEEPALIVE const double* csrbf_model_center_positions(const DecodedModel* m) {
  return &m->file.centers.data()->x;
}
EMSCRIPTEN_KEEPALIVE const float* csrbf_model_coefficients(const DecodedModel* m) {
  return m->file.coefficients.data();
}
EMSCRIPTEN_KEEPALIVE const char* csrbf_model_info(const DecodedModel* m) {
  return m->info_json.c_str();
}
// The canonical dump (spec §12.2); valid until the next call.
EMSCRIPTEN_KEEPALIVE const char* csrbf_model_dump(const DecodedModel* m) {
  g_dump = csrbf::CanonicalDump(m->file);
  return g_dump.c_str();
}
EMSCRIPTEN_KEEPALIVE void csrbf_release_dump() { std::string().swap(g_dump); }

// values[i] = f(queries[i]) and gradients[3i..3i+2] = grad f, for `count`
// query points of 3 doubles; and coverage[i] = the number of centers within
// sigma of queries[i] unless coverage is null (Implicit::EvaluateMany).
// max_center_tests: the work limit of the batch (a double from JavaScript,
// an integer up to 2^53); 0 takes csrbf-dec --eval's, kDefaultCenterTestsPerQuery
// per query, so that a file whose sigma spans the model cannot make a batch
// of queries cost more than it would cost the native tool.
EMSCRIPTEN_KEEPALIVE int csrbf_evaluate(const DecodedModel* m, const double* queries,
                                        uint32_t count, double* values, double* gradients,
                                        uint32_t* coverage, double max_center_tests) {
  std::span<const Vec3> q(reinterpret_cast<const Vec3*>(queries), count);
  const uint64_t limit = max_center_tests > 0
                             ? uint64_t(max_center_tests)
                             : csrbf::kDefaultCenterTestsPerQuery * std::max<uint64_t>(count, 1);
  Status s = m->f.EvaluateMany(q, {values, count}, {reinterpret_cast<Vec3*>(gradients), count},
                               {coverage, coverage ? count : 0}, 1, limit);
  return s.ok() ? 0 : Fail(std::move(s));
}

EMSCRIPTEN_KEEPALIVE int csrbf_mesh(const DecodedModel* m, int resolution, double max_cells,
                                    double max_triangles, WebMesh** out) {
  *out = nullptr;
  auto mesh = csrbf::web::MeshModel(*m, resolution, uint64_t(max_cells), uint64_t(max_triangles));
  if (!mesh.ok()) return Fail(mesh.status());
  *out = new WebMesh(std::move(mesh).value());
  return 0;
}
EMSCRIPTEN_KEEPALIVE void csrbf_mesh_free(WebMesh* m) { delete m; }
EMSCRIPTEN_KEEPALIVE uint32_t csrbf_mesh_vertices(const WebMesh* m) {
  return uint32_t(m->positions.size() / 3);
}
EMSCRIPTEN_KEEPALIVE uint32_t csrbf_mesh_triangles(const WebMesh* m) {
  return uint32_t(m->indices.size() / 3);
}
EMSCRIPTEN_KEEPALIVE const float* csrbf_mesh_positions(const WebMesh* m) {
  return m->positions.data();
}
EMSCRIPTEN_KEEPALIVE const float* csrbf_mesh_normals(const WebMesh* m) { return m->normals.data(); }
EMSCRIPTEN_KEEPALIVE const uint32_t* csrbf_mesh_indices(const WebMesh* m) {
  return m->indices.data();
}

// Bytes of the heap in use (allocated and not yet freed), for the tests that
// check dispose() returns every byte.
EMSCRIPTEN_KEEPALIVE double csrbf_heap_in_use() { return double(mallinfo().uordblks); }

// For the tests of wasm/zstd against frames the zstd tool wrote: out[0] =
// ZSTD_getFrameContentSize (-1 unknown, -2 error), out[1] =
// ZSTD_findFrameCompressedSize, out[2] = ZSTD_decompress into dst; an error
// result as minus its libzstd error code.
EMSCRIPTEN_KEEPALIVE void csrbf_test_zstd(const uint8_t* src, size_t size, uint8_t* dst,
                                          size_t capacity, double* out) {
  const unsigned long long content = ZSTD_getFrameContentSize(src, size);
  out[0] = content == ZSTD_CONTENTSIZE_UNKNOWN ? -1.0
           : content == ZSTD_CONTENTSIZE_ERROR ? -2.0 : double(content);
  auto result = [](size_t r) { return ZSTD_isError(r) ? -double(size_t(0) - r) : double(r); };
  out[1] = result(ZSTD_findFrameCompressedSize(src, size));
  out[2] = result(ZSTD_decompress(dst, capacity, src, size));
}

}  // extern "C"
