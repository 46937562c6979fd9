// The shared machinery of csrbf-bench's sections: a model loaded once with
// its curvatures, nested subsampling ladders (one eq. 9 run gives every
// point count), encoding a given subset through the library's own pipeline
// (encode_internal::EncodeKept, never a second pipeline), and the quality of
// any .csrbf file against the original points.
#ifndef CSRBF_TOOLS_BENCH_BENCH_MODEL_H_
#define CSRBF_TOOLS_BENCH_BENCH_MODEL_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/encoder.h"
#include "csrbf/normalize.h"
#include "csrbf/psnr.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::encode_internal {
struct Selection;
}  // namespace csrbf::encode_internal

namespace csrbf::bench {

struct Model {
  std::string name;  // short label ("bunny", "torus-4000")
  std::string spec;  // what was loaded (path or "generated")
  std::vector<Vec3> positions, normals;  // model units, unit normals
  // Normalized coordinates (bbox diagonal 1) and max(|k1|, |k2|) there, as
  // the encoder computes them (codec/encode/encoder.cc PrepareSelection).
  NormalizeTransform transform;
  std::vector<Vec3> normalized;
  std::vector<double> max_abs_curvature;
  double t_curvature = 0;  // seconds, one MPU fit + evaluation
  double peak = 0;         // bbox diagonal of positions
};

// Builds a Model (computes the curvatures; `positions` and `normals` are moved in).
Result<Model> MakeModel(std::string name, std::string spec, std::vector<Vec3> positions,
                        std::vector<Vec3> normals);
// The short label of a model spec: the file name without folder and .ply,
// or the part after "builtin:".
std::string ModelName(const std::string& spec);
// Loads a PLY path or builtin:NAME (tools/common/ply_input.h) and builds it.
Result<Model> LoadModel(const std::string& spec);

// A torus (ring radius 1, tube radius 0.35) with about `n` points, uniform in
// area, analytic unit normals; deterministic (golden-ratio sequences).
void GenerateTorus(size_t n, std::vector<Vec3>* positions, std::vector<Vec3>* normals);

// One eq. 9 run down to `min_count` points (min_density off, so any count is
// reached). Kept sets of larger counts are this run's prefixes (nesting).
struct Ladder {
  double alpha = 1;
  std::vector<uint32_t> kept;           // at min_count
  std::vector<uint32_t> removal_order;  // first removed first
  std::vector<double> removal_cost;
  double sigma = 0, epsilon = 0;        // normalized units
  double seconds = 0;
};
Result<Ladder> MakeLadder(const Model& m, double alpha, uint32_t min_count);
// The kept set (ascending) at `count` points (min_count <= count <= n).
std::vector<uint32_t> KeptAt(const Ladder& l, uint32_t count);

// `count` indices chosen uniformly at random (fixed seed), ascending.
std::vector<uint32_t> RandomSubset(uint32_t n, uint32_t count, uint32_t seed);

struct EncodeRow {
  bool ok = false;
  std::string error;
  Bytes file;
  EncodeReport report;  // psnr_db etc. against the model's points
};

// Encodes m.positions[kept] with `options` through EncodeKept. Quality is
// measured against all of m's points (between-centers figure included).
// With the encoder's `selection` (its MPU surface), the kept points are
// smoothed as Encode smooths them; without, they are coded as they are.
EncodeRow EncodeSubset(const Model& m, std::span<const uint32_t> kept,
                       const EncodeOptions& options,
                       const encode_internal::Selection* selection = nullptr);

// Encodes points that are not a subset of the model (decimated meshes,
// Draco-decoded points) with EncodeKept, then measures the decoded file
// against the model's original points (no between-centers figure: no point
// is known to be a center).
EncodeRow EncodeForeign(const Model& m, std::span<const Vec3> positions,
                        std::span<const Vec3> normals, const EncodeOptions& options);

// Decodes `file` and measures its function against m's points.
Result<QualityReport> MeasureFile(const Model& m, ByteView file);

// Median of a non-empty list (mean of the middle two for even sizes).
double Median(std::vector<double> v);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_BENCH_MODEL_H_
