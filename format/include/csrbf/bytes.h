// Bounded little-endian byte reading and writing (spec §2: byte order).
//
// All untrusted input passes through ByteReader: it never reads outside the
// view it was given, and every failed read reports kTruncated with the absolute
// byte offset of the field that did not fit. Nothing else in the library does
// pointer arithmetic on input bytes.
#ifndef CSRBF_BYTES_H_
#define CSRBF_BYTES_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "csrbf/status.h"

namespace csrbf {

using ByteView = std::span<const uint8_t>;
using Bytes = std::vector<uint8_t>;
// Where output bytes go, in order (a file, a socket): the container writer
// and Encode deliver to one; a non-ok Status stops the writing.
using ByteSink = std::function<Status(ByteView)>;

inline ByteView AsBytes(std::string_view s) {
  return ByteView(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

// Reads fixed-width little-endian fields from a view. `base_offset` is the
// absolute offset of view[0] in the whole input, so that errors name the
// position in the file rather than in a sub-buffer. `what` names the structure
// being parsed in error messages ("HEAD payload").
class ByteReader {
 public:
  explicit ByteReader(ByteView data, uint64_t base_offset = 0, std::string_view what = "input")
      : data_(data), base_offset_(base_offset), what_(what) {}

  size_t remaining() const { return data_.size() - pos_; }
  size_t position() const { return pos_; }
  // Absolute offset of the next byte.
  uint64_t offset() const { return base_offset_ + pos_; }
  bool empty() const { return remaining() == 0; }

  Result<uint8_t> ReadU8();
  Result<uint16_t> ReadU16();
  Result<uint32_t> ReadU32();
  Result<uint64_t> ReadU64();
  // IEEE-754 binary32/binary64 from their little-endian bit patterns.
  Result<float> ReadF32();
  Result<double> ReadF64();
  // A view of the next n bytes (no copy); fails if fewer remain.
  Result<ByteView> ReadBytes(size_t n);
  Status Skip(size_t n);

  // A Status of the given code at the current offset, message prefixed by `what`.
  Status Error(ErrorCode code, std::string_view message) const;

 private:
  Status Need(size_t n) const;

  ByteView data_;
  size_t pos_ = 0;
  uint64_t base_offset_;
  std::string_view what_;
};

// Appends little-endian fields to a growing buffer. Encoder side: in
// libcsrbfcodec, not in libcsrbfcodec_dec.
class ByteWriter {
 public:
  explicit ByteWriter(Bytes* out) : out_(out) {}
  void WriteU8(uint8_t v) { out_->push_back(v); }
  void WriteU16(uint16_t v);
  void WriteU32(uint32_t v);
  void WriteU64(uint64_t v);
  void WriteF32(float v);
  void WriteF64(double v);
  void WriteBytes(ByteView bytes) { out_->insert(out_->end(), bytes.begin(), bytes.end()); }
  size_t size() const { return out_->size(); }

 private:
  Bytes* out_;
};

// Little-endian loads and stores on raw memory the caller has bounds-checked.
inline uint32_t LoadLE32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
inline void StoreLE32(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v);
  p[1] = uint8_t(v >> 8);
  p[2] = uint8_t(v >> 16);
  p[3] = uint8_t(v >> 24);
}

}  // namespace csrbf

#endif  // CSRBF_BYTES_H_
