// zstd.h for the WebAssembly build: frame checks here and in zstd_frame.cc,
// the decompression itself by fzstd (npm, pure JavaScript; see zstd.h for why),
// which the module's JavaScript defines as csrbfFzstd (wasm/CMakeLists.txt).
//
// fzstd alone would accept frames libzstd rejects (it neither checks that a
// frame produced its declared content size nor verifies the checksum), so
// ZSTD_decompress checks both itself: the WebAssembly decoder accepts exactly
// the frames the native one does.
#include <emscripten.h>
#include <zstd.h>

#include <cstdint>

#include "wasm/zstd/zstd_frame.h"

namespace {

using csrbf::zstd_frame::Error;

// libzstd's threshold: error codes are the last 120 values of size_t.
constexpr size_t kMaxErrorCode = 120;
// libzstd's default ZSTD_d_windowLogMax: frames needing a bigger window fail.
constexpr uint64_t kMaxWindow = uint64_t{1} << 27;

size_t ErrorResult(Error e) { return size_t(0) - size_t(e); }

}  // namespace

// Decompresses the frame src[0, size) into dst[0, capacity) with fzstd's
// streaming decoder, which reports what it really produced. Returns the bytes
// written, -1 for data fzstd rejects, -2 for more than `capacity` bytes.
// fzstd's buffers are JavaScript memory of at most the declared content size
// (<= capacity, checked by the caller); the wasm heap does not grow during the
// call, so HEAPU8 stays valid throughout.
EM_JS(int, csrbf_fzstd_decompress, (uint8_t* dst, size_t capacity, const uint8_t* src, size_t size), {
  var written = 0;
  var tooLarge = false;
  try {
    var stream = new csrbfFzstd.Decompress(function(chunk) {
      if (chunk.length > capacity - written) {
        tooLarge = true;
        throw new Error('zstd output beyond the destination');
      }
      HEAPU8.set(chunk, dst + written);
      written += chunk.length;
    });
    stream.push(HEAPU8.slice(src, src + size), true);
  } catch (e) {
    return tooLarge ? -2 : -1;
  }
  return written;
});

extern "C" {

unsigned ZSTD_isError(size_t code) { return code > size_t(0) - kMaxErrorCode; }

const char* ZSTD_getErrorName(size_t code) {
  if (!ZSTD_isError(code)) return "No error detected";
  switch (Error(int(size_t(0) - code))) {
    case Error::kPrefixUnknown: return "Unknown frame descriptor";
    case Error::kFrameParameterUnsupported: return "Unsupported frame parameter";
    case Error::kWindowTooLarge: return "Frame requires too much memory for decoding";
    case Error::kCorrupt: return "Data corruption detected";
    case Error::kChecksumWrong: return "Restored data doesn't match checksum";
    case Error::kDictionaryWrong: return "Dictionary mismatch";
    case Error::kDstTooSmall: return "Destination buffer is too small";
    case Error::kSrcSizeWrong: return "Src size is incorrect";
    default: return "Error (generic)";
  }
}

unsigned long long ZSTD_getFrameContentSize(const void* src, size_t size) {
  csrbf::zstd_frame::FrameHeader h;
  if (ParseFrameHeader(static_cast<const uint8_t*>(src), size, &h) != Error::kNone)
    return ZSTD_CONTENTSIZE_ERROR;
  return h.has_content_size ? h.content_size : ZSTD_CONTENTSIZE_UNKNOWN;
}

size_t ZSTD_findFrameCompressedSize(const void* src, size_t size) {
  const auto* p = static_cast<const uint8_t*>(src);
  csrbf::zstd_frame::FrameHeader h;
  if (Error e = ParseFrameHeader(p, size, &h); e != Error::kNone) return ErrorResult(e);
  size_t bytes = 0;
  if (Error e = FindFrameBytes(p, size, h, &bytes); e != Error::kNone) return ErrorResult(e);
  return bytes;
}

// Unlike libzstd, src must be exactly one frame and the frame must declare its
// content size: every .csrbf frame does (spec §10.6), and then fzstd never
// allocates more than the caller's capacity.
size_t ZSTD_decompress(void* dst, size_t capacity, const void* src, size_t size) {
  const auto* p = static_cast<const uint8_t*>(src);
  csrbf::zstd_frame::FrameHeader h;
  if (Error e = ParseFrameHeader(p, size, &h); e != Error::kNone) return ErrorResult(e);
  size_t frame_bytes = 0;
  if (Error e = FindFrameBytes(p, size, h, &frame_bytes); e != Error::kNone) return ErrorResult(e);
  if (frame_bytes != size) return ErrorResult(Error::kSrcSizeWrong);
  if (h.skippable) return 0;
  if (h.dictionary_id != 0) return ErrorResult(Error::kDictionaryWrong);
  if (h.window_size > kMaxWindow) return ErrorResult(Error::kWindowTooLarge);
  if (!h.has_content_size || h.content_size > capacity) return ErrorResult(Error::kDstTooSmall);
  auto* out = static_cast<uint8_t*>(dst);
  const int got = csrbf_fzstd_decompress(out, capacity, p, size);
  if (got == -2) return ErrorResult(Error::kDstTooSmall);
  if (got < 0 || uint64_t(got) != h.content_size) return ErrorResult(Error::kCorrupt);
  if (h.checksum) {
    const uint8_t* c = p + size - 4;
    const uint32_t stored = uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 |
                            uint32_t(c[3]) << 24;
    if (uint32_t(csrbf::zstd_frame::Xxh64(out, size_t(got), 0)) != stored)
      return ErrorResult(Error::kChecksumWrong);
  }
  return size_t(got);
}

size_t ZSTD_compressBound(size_t size) { return size + (size >> 8) + 64; }

size_t ZSTD_compress(void*, size_t, const void*, size_t, int) {
  return ErrorResult(Error::kGeneric);  // the WebAssembly module only decodes
}

}  // extern "C"
