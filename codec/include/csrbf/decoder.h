// Decoding a whole .csrbf file into an evaluable implicit function.
//
// Two ways in, with identical results:
//  - DecodeFile(bytes): the whole file in memory;
//  - StreamDecoder: push bytes as they arrive (from a socket, a pipe, a file
//    read in pieces); each stream is decoded as soon as its chunk is complete,
//    and the result is there when DONE arrives. Any split of the input gives
//    the same result.
//
// Every byte is treated as hostile: all errors are Status values with the byte
// offset of the problem (spec §11), memory is bounded by the input
// (spec §11.3), and nothing is allocated per point before the POSN chunk is
// complete.
//
// Thread-safety: a StreamDecoder is used from one thread at a time; a
// DecodedFile and the Implicit made from it are immutable and may be shared.
#ifndef CSRBF_DECODER_H_
#define CSRBF_DECODER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/container.h"
#include "csrbf/header.h"
#include "csrbf/implicit.h"
#include "csrbf/limits.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

struct DecodeOptions {
  Limits limits;
};

// Size of one chunk as read, for reports (csrbf-info, --json).
struct ChunkSize {
  ChunkTag tag = 0;
  uint32_t payload_bytes = 0;
};

// Everything a file holds, decoded, in decoded point order (spec §5.1).
struct DecodedFile {
  Header header;
  uint16_t format_minor = 0;
  std::vector<Vec3> positions;     // N dequantized surface points (spec §5.2)
  std::vector<Vec3> normals;       // N decoded unit normals (spec §9)
  std::vector<uint8_t> halvings;   // N off-surface halvings, all 0 when uniform (spec §7)
  std::vector<float> coefficients; // 2N: [0, N) surface centers, [N, 2N) partners (spec §10)
  std::vector<Vec3> centers;       // 2N rebuilt centers (spec §5.3)
  std::string meta;                // contents of the optional `meta` chunks, concatenated
  std::vector<ChunkSize> chunks;   // every chunk in file order, DONE included
  uint64_t file_bytes = 0;

  // The decoded function f (spec §5). Fails only on an internal inconsistency.
  Result<Implicit> MakeImplicit() const;
};

class StreamDecoder {
 public:
  explicit StreamDecoder(const DecodeOptions& options = DecodeOptions());

  // Feeds the next bytes of the file. Returns the first error found (then
  // every later call returns it too), or OK when all pushed bytes were
  // accepted (the file may still be incomplete).
  Status Push(ByteView data);
  // Declares the end of the input: OK when the file was complete, kTruncated
  // (with the offset where it ended) otherwise.
  Status Finish();

  bool has_header() const { return have_header_; }
  const Header& header() const { return file_.header; }
  bool done() const { return done_; }
  // The decoded file; complete once done() is true.
  const DecodedFile& result() const { return file_; }
  DecodedFile TakeResult() { return std::move(file_); }

 private:
  Status Drain();
  Status DecodeStream(const ChunkView& chunk);

  DecodeOptions options_;
  ContainerReader reader_;
  DecodedFile file_;
  bool have_header_ = false;
  bool done_ = false;
  Status error_;
};

// One-shot decode of a complete file.
Result<DecodedFile> DecodeFile(ByteView file, const DecodeOptions& options = DecodeOptions());

}  // namespace csrbf

#endif  // CSRBF_DECODER_H_
