// The part of libzstd's API (zstd.h, 1.5) that csrbf_coef calls, for the
// WebAssembly build. Debian's libzstd is a native library, and no Debian
// binary package ships the zstd C sources to compile for WebAssembly, so
// there the decompression itself is done by the npm package fzstd (pure
// JavaScript), called from zstd_api.cc; the frame checks around it (header,
// block walk, content checksum) are zstd_frame.cc. The native build uses the
// real <zstd.h> from libzstd-dev and never sees this file.
//
// Semantics follow libzstd: size_t results encode errors as values above
// (size_t)-ZSTD_kMaxErrorCode, tested by ZSTD_isError. Compression is not in
// the decoder module: ZSTD_compress always fails (ZSTD_compressBound is kept
// because the decoder library still links the encoder's coefficient coder).
#ifndef CSRBF_WASM_ZSTD_ZSTD_H_
#define CSRBF_WASM_ZSTD_ZSTD_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ZSTD_CONTENTSIZE_UNKNOWN (0ULL - 1)
#define ZSTD_CONTENTSIZE_ERROR (0ULL - 2)

unsigned ZSTD_isError(size_t code);
const char* ZSTD_getErrorName(size_t code);

// The content size a frame header declares; ZSTD_CONTENTSIZE_UNKNOWN when it
// declares none, ZSTD_CONTENTSIZE_ERROR when src does not start with a whole
// valid frame header. A skippable frame has content size 0.
unsigned long long ZSTD_getFrameContentSize(const void* src, size_t src_size);
// Bytes of the first frame in src (header, blocks, checksum), or an error.
size_t ZSTD_findFrameCompressedSize(const void* src, size_t src_size);
// Decompresses the single frame that src holds exactly into dst; returns the
// bytes written or an error (content larger than dst_capacity, content size
// not as declared, content checksum mismatch, corrupt data, a dictionary or a
// window beyond 2^27 bytes).
size_t ZSTD_decompress(void* dst, size_t dst_capacity, const void* src, size_t src_size);

size_t ZSTD_compressBound(size_t src_size);
size_t ZSTD_compress(void* dst, size_t dst_capacity, const void* src, size_t src_size,
                     int level);

#ifdef __cplusplus
}
#endif

#endif  // CSRBF_WASM_ZSTD_ZSTD_H_
