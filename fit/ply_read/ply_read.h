// Internal: the PLY reader with the normal estimation it is given. The reader
// (fit/ply, decoder side) takes normals from the file or from its faces; the
// PCA estimation for point sets without them and the patch for vertices no
// face touches are encoder side (fit/io, normals.h), handed in by ReadPly*.
// Null: ReadPlyAsGiven*, which never estimates.
#ifndef CSRBF_FIT_PLY_READ_PLY_READ_H_
#define CSRBF_FIT_PLY_READ_PLY_READ_H_

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/ply.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::ply_internal {

struct NormalEstimation {
  Result<std::vector<Vec3>> (*estimate)(std::span<const Vec3> positions, int k);
  size_t (*patch)(std::span<const Vec3> positions, std::span<const uint8_t> missing,
                  std::span<Vec3> normals, int k);
};

// The contracts of ply.h's readers, unguarded (callers wrap them in GuardApi).
Result<PointCloud> Read(ByteView data, const PlyReadOptions& options,
                        const NormalEstimation* estimation);
Result<PointCloud> ReadStream(std::istream& in, const std::string& name,
                              const PlyReadOptions& options, const NormalEstimation* estimation);
Result<PointCloud> ReadFile(const std::string& path, const PlyReadOptions& options,
                            const NormalEstimation* estimation);

}  // namespace csrbf::ply_internal

#endif  // CSRBF_FIT_PLY_READ_PLY_READ_H_
