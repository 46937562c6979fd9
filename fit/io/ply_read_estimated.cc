// ReadPly*: the PLY reader (fit/ply) with normal estimation for point sets
// without normals (normals.h), so the encoder side always gets normals.
#include <istream>
#include <string>

#include "csrbf/normals.h"
#include "csrbf/ply.h"
#include "fit/ply_read/ply_read.h"
#include "format/api_guard.h"

namespace csrbf {
namespace {

constexpr ply_internal::NormalEstimation kEstimation{&EstimateNormals, &PatchMissingNormals};

}  // namespace

Result<PointCloud> ReadPly(ByteView data, const PlyReadOptions& options) {
  return GuardApi("ReadPly", [&] { return ply_internal::Read(data, options, &kEstimation); });
}

Result<PointCloud> ReadPlyFile(const std::string& path, const PlyReadOptions& options) {
  return GuardApi("ReadPlyFile", [&] { return ply_internal::ReadFile(path, options, &kEstimation); });
}

Result<PointCloud> ReadPlyStream(std::istream& in, const std::string& name,
                                 const PlyReadOptions& options) {
  return GuardApi("ReadPlyStream",
                  [&] { return ply_internal::ReadStream(in, name, options, &kEstimation); });
}

}  // namespace csrbf
