// Surface normals for point sets without them. ReadPly calls these; they are
// public for point sets that come from elsewhere. FaceNormals and
// SignedVolume are pure geometry, decoder side (module csrbf_ply);
// EstimateNormals and PatchMissingNormals are encoder side (module
// csrbf_fit_io: kd-tree and Eigen).
#ifndef CSRBF_NORMALS_H_
#define CSRBF_NORMALS_H_

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// Area-weighted vertex normals: each triangle adds its unnormalized normal
// (b - a) x (c - a), whose length is twice its area, to its three vertices;
// the sums are normalized. Orientation follows the triangles' winding
// (counter-clockwise seen from outside gives outward normals). Vertices with
// no non-degenerate incident triangle get (0, 0, 0) and missing[v] = 1
// (`missing` may be null). Triangle indices must be < positions.size()
// (kInvalidArgument otherwise).
Result<std::vector<Vec3>> FaceNormals(std::span<const Vec3> positions,
                                      std::span<const std::array<uint32_t, 3>> triangles,
                                      std::vector<uint8_t>* missing);

// Signed volume enclosed by the triangles, (1/6) sum a . (b x c): positive
// when the winding is counter-clockwise seen from outside. For an open scan
// (holes) it is still dominated by the enclosed part, which is why ReadPly
// uses its sign to orient face normals outward. Indices must be in range
// (out-of-range triangles are ignored).
double SignedVolume(std::span<const Vec3> positions,
                    std::span<const std::array<uint32_t, 3>> triangles);

// PCA normals: the least-variance direction of each point's k nearest
// neighbours (itself included), then oriented consistently by propagation
// along a minimum spanning tree of the k-NN graph with edge cost
// 1 - |n_i . n_j| (Hoppe et al. 1992). Each connected component starts from
// its point of largest z, whose normal is made to point to +z: for a closed
// shape that is outward. k is clamped to [3, 64]. kInvalidArgument for fewer
// than 3 points or non-finite input.
Result<std::vector<Vec3>> EstimateNormals(std::span<const Vec3> positions, int k = 12);

// For every v with missing[v] != 0, replaces normals[v] by its PCA normal
// oriented to agree with the nearest neighbours that are not missing (by the
// sign of the sum of their dot products); when none of its k neighbours has a
// normal, the orientation comes from a propagation among the missing ones as
// in EstimateNormals. Returns how many were patched.
size_t PatchMissingNormals(std::span<const Vec3> positions, std::span<const uint8_t> missing,
                           std::span<Vec3> normals, int k = 12);

}  // namespace csrbf

#endif  // CSRBF_NORMALS_H_
