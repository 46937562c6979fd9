// The shapes the tools generate in code ("builtin:NAME"), each with a trait
// the test models may lack, so that measurements do not rest on scans alone:
//
//   torus, sphere  analytic normals, uniform low-discrepancy samples, no faces
//   adaptive       a closed peanut-shaped surface of revolution whose vertex
//                  spacing grows 10x from one end to the other: density
//                  varying 100:1 with near-equilateral triangles (as an
//                  adaptively meshed model)
//   thin           a disc 0.02 thick (radius 1) on a stem of radius 0.03:
//                  sheets and parts thinner than the reconstruction support
//   cad            a box (2 x 2 x 0.8) with a cylinder (radius 0.5, height
//                  0.7) standing on it: flat faces, 90-degree edges, corners
//   noisy          a torus (R = 1, r = 0.35) whose vertices are moved along
//                  the normal by Gaussian noise of sigma 0.004 (0.14% of the
//                  bounding-box diagonal, 2.83); normals from the noisy faces
//   open           a wavy square sheet z = 0.15 sin(3x) cos(2y) over
//                  [-1, 1]^2: an open surface with one boundary loop and
//                  four corners
//   far            the torus of `noisy` without noise, moved by
//                  (1e6, 1e6, 1e6): coordinates far from the origin
//
// All but torus and sphere are triangle meshes (InputCloud::triangles) with
// area-weighted face normals. Deterministic: the same points on every run
// (the noise comes from a fixed-seed std::mt19937_64 through Box-Muller, so
// it depends on nothing but the C library's log and cos).
#ifndef CSRBF_TOOLS_BUILTIN_SHAPES_H_
#define CSRBF_TOOLS_BUILTIN_SHAPES_H_

#include <string>
#include <vector>

#include "csrbf/status.h"
#include "tools/common/ply_input.h"

namespace csrbf::tools {

// The names above, in that order.
const std::vector<std::string>& BuiltinShapes();

// The shape `name` with about `points` vertices (0: its default size,
// 40,000 for torus, 20,000 for sphere and about 40,000 for the others).
// kInvalidArgument for an unknown name or points outside [200, 4,000,000].
Result<InputCloud> GenerateShape(const std::string& name, size_t points = 0);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_BUILTIN_SHAPES_H_
