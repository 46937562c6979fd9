// The .csrbf container (spec §2-§3): a 12-byte preamble, then chunks, each
// with a tag, a length, a payload and a CRC-32C, ending with DONE.
//
// The writer emits bytes strictly forward (it never seeks back), so a file can
// be written to a pipe. The reader is push-style: feed it bytes in any split,
// poll events; it buffers at most one partial chunk, checks every length
// against the limits before buffering, and checks each CRC before it hands a
// payload out. Splitting the input differently never changes the result.
#ifndef CSRBF_CONTAINER_H_
#define CSRBF_CONTAINER_H_

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/header.h"
#include "csrbf/limits.h"
#include "csrbf/status.h"

namespace csrbf {

// spec §2.1. 0x89 is not ASCII and cannot start a UTF-8 sequence; CR LF catches
// line-ending conversion, as in PNG.
inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'C', 'S', 'R', 'B', 'F', 0x0D, 0x0A};
inline constexpr uint16_t kFormatMajor = 1;
inline constexpr uint16_t kFormatMinor = 0;
inline constexpr size_t kPreambleSize = 12;     // magic, major, minor
inline constexpr size_t kChunkHeaderSize = 8;   // tag, length
inline constexpr size_t kChunkTrailerSize = 4;  // CRC-32C

// A chunk tag: four ASCII letters, read as a little-endian u32 of their bytes.
using ChunkTag = uint32_t;
constexpr ChunkTag MakeTag(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
         uint32_t(uint8_t(s[3])) << 24;
}
std::string TagName(ChunkTag tag);  // "HEAD", or hex for non-printable tags

// spec §3.2: the chunks of format 1.
inline constexpr ChunkTag kTagHead = MakeTag("HEAD");
inline constexpr ChunkTag kTagPositions = MakeTag("POSN");
inline constexpr ChunkTag kTagNormals = MakeTag("NORM");
inline constexpr ChunkTag kTagHalvings = MakeTag("OFFS");
inline constexpr ChunkTag kTagCoefficients = MakeTag("COEF");
inline constexpr ChunkTag kTagDone = MakeTag("DONE");
inline constexpr ChunkTag kTagMeta = MakeTag("meta");  // optional UTF-8 text

// spec §3.1: a tag whose first byte is a lowercase ASCII letter marks an
// optional chunk, which a reader that does not know it skips; any other tag
// is mandatory, and an unknown mandatory chunk is kUnsupportedFeature.
constexpr bool IsOptionalTag(ChunkTag tag) {
  uint8_t c = uint8_t(tag);
  return c >= 'a' && c <= 'z';
}

// spec §3.4: the minimum payload of a stream chunk for a file of N points.
constexpr uint64_t MinStreamPayload(uint32_t point_count) {
  return (uint64_t{point_count} + 7) / 8;
}

// Writes a container forward to a sink. Usage: WriteHeader, then the stream
// chunks in spec order (optional chunks anywhere after HEAD), then Finish.
// The writer checks the spec order and sizes, so it cannot produce a file the
// reader rejects for structure.
// Encoder side: in libcsrbfcodec, not in the decoder-only libcsrbfcodec_dec.
class ContainerWriter {
 public:
  explicit ContainerWriter(ByteSink sink) : sink_(std::move(sink)) {}

  // Writes the preamble and the HEAD chunk. The header must validate.
  Status WriteHeader(const Header& header);
  // Writes one chunk. Stream payloads shorter than MinStreamPayload are padded
  // with zero bytes (spec §3.4).
  Status WriteChunk(ChunkTag tag, ByteView payload);
  // Writes DONE. No chunk may follow.
  Status Finish();

  uint64_t bytes_written() const { return written_; }

 private:
  Status WriteHeaderUnguarded(const Header& header);
  Status WriteChunkUnguarded(ChunkTag tag, ByteView payload);
  Status FinishUnguarded();
  Status Emit(ChunkTag tag, ByteView payload);

  ByteSink sink_;
  Header header_;
  bool have_header_ = false;
  bool done_ = false;
  size_t next_stream_ = 0;
  uint64_t written_ = 0;
};

// Convenience: a ContainerWriter appending to a byte vector.
ByteSink AppendTo(Bytes* out);

// What ContainerReader::Next() found.
enum class ContainerEvent {
  kNeedMoreInput,  // push more bytes (or Close() if there are none)
  kHeader,         // header() is valid from now on
  kChunk,          // chunk() holds a mandatory stream chunk, CRC checked
  kOptionalChunk,  // chunk() holds an optional chunk (known or not), CRC checked
  kDone,           // DONE read; the file is structurally complete
};

struct ChunkView {
  ChunkTag tag = 0;
  ByteView payload;         // valid until the next Push() or Next()
  uint64_t offset = 0;      // absolute offset of the chunk's tag
  uint64_t payload_offset = 0;
};

class ContainerReader {
 public:
  explicit ContainerReader(const Limits& limits = Limits()) : limits_(limits) {}

  // Appends input. Bytes after DONE, and running out of memory while
  // buffering, are errors reported by Next().
  void Push(ByteView data);
  // Declares the end of input: Next() then reports kTruncated instead of
  // kNeedMoreInput when the file is incomplete.
  void Close() { closed_ = true; }

  // Parses as far as the buffered bytes allow and returns the next event, or
  // the first error (sticky: every later call returns the same error).
  Result<ContainerEvent> Next();

  const Header& header() const { return header_; }
  uint16_t format_minor() const { return minor_; }
  const ChunkView& chunk() const { return chunk_; }
  bool done() const { return state_ == State::kDone; }
  // Bytes held in the internal buffer (at most one chunk plus what was pushed).
  size_t buffered() const { return buffer_.size() - consumed_; }

 private:
  enum class State { kPreamble, kHead, kChunks, kDone, kFailed };
  Result<ContainerEvent> NextUnguarded();
  Status Fail(Status s);
  Result<ContainerEvent> NeedMore(const char* what);
  // The next mandatory stream tag the header calls for, or kTagDone.
  ChunkTag ExpectedStream() const;

  Limits limits_;
  std::vector<uint8_t> buffer_;
  size_t consumed_ = 0;      // bytes of buffer_ already parsed
  uint64_t base_ = 0;        // absolute offset of buffer_[0]
  bool closed_ = false;
  State state_ = State::kPreamble;
  Status error_;
  Header header_;
  uint16_t minor_ = 0;
  size_t next_stream_ = 0;   // index into the stream order of spec §3.3
  ChunkView chunk_;
};

// The mandatory stream chunks a file with this header holds, in order
// (spec §3.3): POSN, NORM, [OFFS if offsurface_rule = halvings], COEF.
std::vector<ChunkTag> StreamOrder(const Header& header);

// For csrbf-info: every chunk of a complete file with its size and whether its
// CRC matches, without stopping at the first bad one. Stops at DONE, at a
// length that runs past the end, or after `max_chunks` chunks (then
// `problem` is kLimitExceeded). By default every chunk is listed: each costs
// at least 12 input bytes and its ChunkInfo 24 bytes, so the listing is
// bounded by the input.
struct ChunkInfo {
  ChunkTag tag = 0;
  uint64_t offset = 0;
  uint32_t payload_bytes = 0;
  bool crc_ok = false;
};
struct ContainerSummary {
  uint16_t format_major = 0, format_minor = 0;
  std::vector<ChunkInfo> chunks;
  Status problem;  // first structural problem, if any
};
ContainerSummary ListChunks(ByteView file, size_t max_chunks = SIZE_MAX);

}  // namespace csrbf

#endif  // CSRBF_CONTAINER_H_
