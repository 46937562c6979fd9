// A small software renderer so that a user can look at a decoded surface:
// csrbf-dec --render OUT.png.
//
// A z-buffered rasterizer with a fixed 3/4 view (35 degrees around the up
// axis +y, 20 degrees from above), orthographic, the mesh centered and fitted
// to 90% of the frame; Lambert shading from a key and a fill light plus
// ambient and a little Blinn specular, a grey-blue material on a light
// gradient background, 2x2 supersampled. Back faces (seen through holes of
// an open surface) are drawn in a warmer tone so they are recognisable.
// Smooth shading uses mesh.normals when present, else face normals.
//
// Thread-compatible: no shared state.
#ifndef CSRBF_TOOLS_RENDER_H_
#define CSRBF_TOOLS_RENDER_H_

#include <array>
#include <cstdint>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/mesh.h"
#include "csrbf/status.h"

namespace csrbf::tools {

inline constexpr int kMinRenderSize = 16;
inline constexpr int kMaxRenderSize = 8192;

struct RenderOptions {
  int width = 800;
  int height = 800;
  // A bound on the rasterizer's work, in pixel tests (each triangle tests
  // the supersampled pixels of its screen bounding box): 0, the default,
  // allows 64 per supersampled pixel plus 16 per triangle, far above what a
  // mesh of small triangles needs (a few per pixel); large triangles that
  // overlap again and again hit it. Past it: kLimitExceeded.
  uint64_t max_pixel_tests = 0;
};
// The default bound for a mesh of `triangles` triangles.
uint64_t DefaultRenderPixelTests(const RenderOptions& options, size_t triangles);

// 8-bit RGB, rows top to bottom, 3 bytes per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

// The background colour at row y (a vertical gradient), for tests and for
// callers that composite.
std::array<uint8_t, 3> RenderBackground(int y, int height);

// kInvalidArgument: width or height outside [kMinRenderSize, kMaxRenderSize],
// no triangles, a triangle indexing past the vertices, normals of the wrong
// size, or a non-finite vertex. kLimitExceeded: the pixel tests above
// max_pixel_tests. kOutOfMemory: the system ran out of memory.
Result<RgbImage> RenderMesh(const TriangleMesh& mesh, const RenderOptions& options = {});

// PNG (8-bit RGB, no interlace) of an image. kInvalidArgument for a bad
// size; kIoError if libpng fails.
Result<Bytes> EncodePng(const RgbImage& image);

// RenderMesh then EncodePng.
Result<Bytes> RenderMeshPng(const TriangleMesh& mesh, const RenderOptions& options = {});

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_RENDER_H_
