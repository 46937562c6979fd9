// PLY point-set input and output, decoder side (in libcsrbfcodec_dec):
// writing and the type names (module csrbf_ply), and parsing (module
// csrbf_ply_read, not in the WebAssembly module): ReadPlyAsGiven* take
// normals from the file or its faces only. ReadPly* add the normal
// estimation of normals.h for files without them, which is encoder side
// (module csrbf_fit_io, in libcsrbfcodec only).
//
// Reads what real files contain: `ascii`, `binary_little_endian` and
// `binary_big_endian`; any property order and any scalar type (char/int8,
// uchar/uint8, short/int16, ushort/uint16, int/int32, uint/uint32,
// float/float32, double/float64); extra vertex properties (confidence,
// intensity, colours, ...) kept by name or ignored; `face` and `tristrips`
// elements used for normals; any other element (including list properties)
// skipped; `comment` and `obj_info` lines kept.
//
// Hostile input: every count is bounded by the bytes left before anything is
// allocated, every index is range-checked, and no input makes the reader
// crash, hang or read out of bounds. Errors are kCorrupt / kTruncated /
// kLimitExceeded / kUnsupportedFeature with a message naming the header line,
// the ASCII body line, or the absolute byte offset (Status::offset()) of the
// problem.
//
// Thread-compatible: no shared state.
#ifndef CSRBF_PLY_H_
#define CSRBF_PLY_H_

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

enum class PlyScalarType : uint8_t {
  kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64
};
// The PLY spelling used when writing: "char", "uchar", ..., "float", "double".
std::string_view PlyScalarTypeName(PlyScalarType t);

enum class PlyFormat : uint8_t { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

// Where PointCloud::normals came from.
enum class NormalSource : uint8_t {
  kNone,       // no normals (none in the file, and compute_normals = false, or
               // ReadPlyAsGiven* without faces that reach every vertex)
  kFromFile,   // the file's nx ny nz
  kFromFaces,  // area-weighted average of the incident faces' normals
  kEstimated,  // PCA over k nearest neighbours, oriented by MST propagation
};
std::string_view NormalSourceName(NormalSource s);  // "file", "faces", "estimated", "none"

// A named per-vertex scalar property other than x y z nx ny nz.
struct PlyProperty {
  std::string name;
  PlyScalarType type = PlyScalarType::kFloat32;  // as read; used again when writing
  std::vector<double> values;                    // one per vertex (exact for every type)
};

struct PointCloud {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // empty, or one unit vector per position
  NormalSource normal_source = NormalSource::kNone;
  // With kFromFaces: vertices no face touches (or whose faces are all
  // degenerate) get a PCA normal oriented like their neighbours' instead; this
  // counts them.
  size_t normals_patched = 0;
  // With kFromFaces: true when the faces were wound inward (negative signed
  // volume, normals.h) and every normal was flipped to point outward.
  bool normals_flipped = false;
  std::vector<PlyProperty> extra;
  std::vector<std::string> comments;  // "comment" lines, text after the keyword
  std::vector<std::string> obj_info;  // "obj_info" lines
  // Triangles from `face` (fan-triangulated polygons) and `tristrips`
  // (restart index -1), only with PlyReadOptions::keep_triangles.
  std::vector<std::array<uint32_t, 3>> triangles;
  // Types of positions / normals in the file read (used again when writing).
  PlyScalarType position_type = PlyScalarType::kFloat32;
  PlyScalarType normal_type = PlyScalarType::kFloat32;
};

struct PlyReadOptions {
  bool keep_extra_properties = true;
  bool keep_triangles = false;
  // When the file has no nx ny nz: from faces when it has faces, else
  // EstimateNormals (normals.h). False leaves normals empty (kNone).
  bool compute_normals = true;
  int estimate_neighbors = 12;  // k for PCA normals
  uint64_t max_vertices = uint64_t{1} << 28;
  uint64_t max_header_bytes = uint64_t{1} << 20;
  // ReadPlyFile / ReadPlyStream: input longer than this is kLimitExceeded,
  // so an endless stream fails instead of exhausting memory.
  uint64_t max_input_bytes = uint64_t{1} << 33;  // 8 GiB
};

// ASCII bodies are read line by line: each element instance (vertex, face,
// ...) is one line; blank lines between instances and trailing whitespace are
// tolerated, anything else after the last element is kCorrupt. Binary bodies
// may be followed by padding, which is ignored.
Result<PointCloud> ReadPly(ByteView data, const PlyReadOptions& options = {});
// Reads a file in pieces, so FIFOs, devices and process substitutions
// (/dev/fd/N) work like regular files. It stops reading as soon as the header
// shows the input is not a PLY or is malformed, never reads past the largest
// body a binary header allows, and never past max_input_bytes. kIoError (with
// the reason) when it cannot be opened or read, or is a directory.
Result<PointCloud> ReadPlyFile(const std::string& path, const PlyReadOptions& options = {});
// The same from an open stream (e.g. std::cin); `name` is used in messages.
Result<PointCloud> ReadPlyStream(std::istream& in, const std::string& name,
                                 const PlyReadOptions& options = {});

// The same without normal estimation (decoder side): normals come from the
// file's nx ny nz or, with compute_normals, from its faces when they reach
// every vertex; otherwise the cloud has none (kNone; normals_patched = 0).
Result<PointCloud> ReadPlyAsGiven(ByteView data, const PlyReadOptions& options = {});
Result<PointCloud> ReadPlyFileAsGiven(const std::string& path, const PlyReadOptions& options = {});
Result<PointCloud> ReadPlyStreamAsGiven(std::istream& in, const std::string& name,
                                        const PlyReadOptions& options = {});

struct PlyWriteOptions {
  PlyFormat format = PlyFormat::kBinaryLittleEndian;
  bool write_normals = true;        // when the cloud has normals
  bool write_extra = true;          // cloud.extra, in order
  std::vector<std::string> comments;  // extra comment lines, written after cloud.comments
  // Write x y z (and nx ny nz) as double instead of the cloud's types; use for
  // decoded geometry that must round-trip bit-exactly.
  bool positions_as_double = false;
};

// Writes vertex element only: x y z [nx ny nz] [extra...]. ASCII values are
// written with enough digits to read back exactly (%.9g for float, %.17g for
// double). Positions and normals keep the cloud's type when it is float or
// double (integer types become double for positions, float for normals).
// kInvalidArgument when a normal or property array has the wrong length, a
// property name repeats another written property, or a name/comment contains
// a newline or NUL or (names) whitespace.
Result<Bytes> WritePly(const PointCloud& cloud, const PlyWriteOptions& options = {});
Status WritePlyFile(const std::string& path, const PointCloud& cloud,
                    const PlyWriteOptions& options = {});

}  // namespace csrbf

#endif  // CSRBF_PLY_H_
