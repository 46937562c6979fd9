// Zstandard frame structure (RFC 8878 §3.1): what the WebAssembly build's
// zstd.h needs around the decompression fzstd does: the frame header, the walk
// over block headers that gives a frame's length, and the XXH64 content
// checksum. Plain C++, no Emscripten: every function is bounded by its input
// length and never reads past it.
#ifndef CSRBF_WASM_ZSTD_ZSTD_FRAME_H_
#define CSRBF_WASM_ZSTD_ZSTD_FRAME_H_

#include <cstddef>
#include <cstdint>

namespace csrbf::zstd_frame {

// The libzstd error each failure corresponds to (ZSTD_ErrorCode values, so
// that ZSTD_getErrorName can name them as libzstd does).
enum class Error : int {
  kNone = 0,
  kGeneric = 1,
  kPrefixUnknown = 10,      // not a zstd or skippable frame magic
  kFrameParameterUnsupported = 14,  // reserved header bit set
  kWindowTooLarge = 16,
  kCorrupt = 20,            // reserved block type, or data fzstd rejects
  kChecksumWrong = 22,
  kDictionaryWrong = 32,    // the frame needs a dictionary
  kDstTooSmall = 70,
  kSrcSizeWrong = 72,       // the input ends inside the frame, or has bytes after it
};

struct FrameHeader {
  bool skippable = false;
  bool has_content_size = false;
  uint64_t content_size = 0;  // 0 for a skippable frame
  bool checksum = false;      // Content_Checksum_Flag: 4 bytes after the last block
  uint32_t dictionary_id = 0;
  uint64_t window_size = 0;
  size_t header_bytes = 0;    // magic included; for a skippable frame all 8 bytes before its data
  uint32_t skippable_bytes = 0;
};

// RFC 8878 §3.1.1.1 (and §3.1.2 for skippable frames). kSrcSizeWrong when
// `size` ends inside the header.
Error ParseFrameHeader(const uint8_t* src, size_t size, FrameHeader* header);

// Bytes of the whole frame that starts at src (header, every block up to the
// one flagged last, checksum), walking the 3-byte block headers (§3.1.1.2).
Error FindFrameBytes(const uint8_t* src, size_t size, const FrameHeader& header,
                     size_t* frame_bytes);

// XXH64 of data with the given seed; a frame's checksum is the low 32 bits
// of XXH64(content, 0), little-endian (§3.1.1).
uint64_t Xxh64(const uint8_t* data, size_t size, uint64_t seed);

}  // namespace csrbf::zstd_frame

#endif  // CSRBF_WASM_ZSTD_ZSTD_FRAME_H_
