// The external baselines, run as subprocesses in the same run as our coder:
// Draco point-cloud compression (draco_encoder / draco_decoder) and the
// general-purpose compressors zstd -19, xz -9e and 7-Zip PPMd, and fpzip. A missing
// binary is reported as kUnsupportedFeature naming it, so callers can write
// "not measured" and carry on.
#ifndef CSRBF_TOOLS_BENCH_BASELINES_H_
#define CSRBF_TOOLS_BENCH_BASELINES_H_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf::bench {

// Writes a binary PLY of float32 x y z nx ny nz.
Status WritePointPly(const std::string& path, std::span<const Vec3> positions,
                     std::span<const Vec3> normals);

struct DracoResult {
  uint64_t bytes = 0;
  double encode_seconds = 0, decode_seconds = 0;  // medians, process wall time
  std::vector<Vec3> positions, normals;            // decoded
};

// Encodes the points with `draco_encoder -point_cloud -qp qp -qn qn -cl 10`
// and decodes them back, `repeats` times each (median times). Scratch files
// go in work_dir with stem `stem`.
Result<DracoResult> DracoRoundTrip(const std::string& work_dir, const std::string& stem,
                                   std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   int qp, int qn, int repeats);

struct DracoMeshResult {
  uint64_t bytes = 0;
  double encode_seconds = 0, decode_seconds = 0;  // process wall time, one run each
  std::vector<Vec3> vertices;                      // decoded
  std::vector<std::array<uint32_t, 3>> triangles;  // decoded
};

// The mesh through Draco's mesh coder as a user runs it: written as a
// binary PLY (float32 x y z, no normals), `draco_encoder -i IN -o OUT -cl 10
// -qp qp` (edgebreaker, positions only) and `draco_decoder` back to PLY.
Result<DracoMeshResult> DracoMeshRoundTrip(const std::string& work_dir, const std::string& stem,
                                           std::span<const Vec3> vertices,
                                           std::span<const std::array<uint32_t, 3>> triangles,
                                           int qp);

enum class Compressor { kZstd19, kXz9e, kPpmd7z };
const char* CompressorName(Compressor c);  // "zstd -19", "xz -9e", "7z PPMd"

// Compressed size of the file at `path` (the compressor writes next to it).
// 7z's size includes its archive headers (about 100-150 bytes).
Result<uint64_t> CompressedSize(Compressor c, const std::string& path);

// fpzip (Lindstrom & Isenburg's predictive float coder, the fpzip-utils
// binary) on the 2N coefficients given in interleaved order (surface,
// partner, surface, ...). Its predictor follows the array's layout, so this
// returns the smallest of three: 1D over the surface values then the partner
// values, and 2D as N rows of (surface, partner) or 2 rows of N.
Result<uint64_t> FpzipBestSize(const std::string& work_dir, std::span<const float> interleaved);

// Writes the raw little-endian float32 values.
Status WriteFloats(const std::string& path, std::span<const float> values);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_BASELINES_H_
