// Input point sets for the tools: a PLY file ("-" for stdin) or a built-in
// shape generated in code ("builtin:torus", "builtin:sphere"), with unit normals.
#ifndef CSRBF_TOOLS_PLY_INPUT_H_
#define CSRBF_TOOLS_PLY_INPUT_H_

#include <array>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "csrbf/ply.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::tools {

struct InputCloud {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  // The file's faces as triangles (empty for a point set or a built-in
  // shape): the reference of the exact error's reverse direction.
  std::vector<std::array<uint32_t, 3>> triangles;
  std::string normal_source;  // "file", "faces", "estimated", "analytic"
  std::string description;
  // Vertex properties of the file besides x y z nx ny nz (colours,
  // intensity, ...), which a .csrbf does not store.
  std::vector<std::string> ignored_properties;
};

// `spec` is a path (read as a stream: FIFOs and /dev/fd/N work), "-" for
// standard input, or builtin:NAME. kInvalidArgument for an unknown builtin,
// or for a file without normals whose normals cannot be estimated. Encoder
// side (ply_input_estimated.cc, csrbf_tool_common): it estimates the normals
// a file lacks (ReadPly).
Result<InputCloud> LoadPointCloud(const std::string& spec);

// The same without normal estimation (ReadPlyAsGiven: decoder side, for
// csrbf-info): normals from the file, its faces or the shape, else none.
Result<InputCloud> LoadPointCloudAsGiven(const std::string& spec);

// Both, with the PLY readers they use.
struct PlyReaders {
  Result<PointCloud> (*file)(const std::string& path, const PlyReadOptions& options);
  Result<PointCloud> (*stream)(std::istream& in, const std::string& name,
                               const PlyReadOptions& options);
};
Result<InputCloud> LoadPointCloudWith(const std::string& spec, const PlyReaders& read);

// The shapes `builtin:` knows, for --help.
const char* BuiltinShapeNames();

// MPEG point-cloud metrics between an original and a decoded point set: D1
// (point to point) and D2 (point to plane, along the normal of the nearest
// point of the other set), each the symmetric maximum of the two directions'
// mean squared errors, as PSNR = 10 log10(peak^2 / mse) with the given peak.
struct PointToSurfaceReport {
  double d1_psnr_db = 0;
  double d2_psnr_db = 0;
};
// kInvalidArgument for points that are not finite (NearestPoints).
Result<PointToSurfaceReport> MeasurePointToSurface(std::span<const Vec3> original,
                                                   std::span<const Vec3> decoded,
                                                   std::span<const Vec3> decoded_normals,
                                                   double peak,
                                                   std::span<const Vec3> original_normals = {});

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_PLY_INPUT_H_
