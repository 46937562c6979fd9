// Little-endian ByteWriter (encoder side; the bounded reader is
// format/bytes.cc).
#include <bit>

#include "csrbf/bytes.h"

namespace csrbf {

void ByteWriter::WriteU16(uint16_t v) {
  out_->push_back(uint8_t(v));
  out_->push_back(uint8_t(v >> 8));
}

void ByteWriter::WriteU32(uint32_t v) {
  uint8_t b[4];
  StoreLE32(b, v);
  out_->insert(out_->end(), b, b + 4);
}

void ByteWriter::WriteU64(uint64_t v) {
  WriteU32(uint32_t(v));
  WriteU32(uint32_t(v >> 32));
}

void ByteWriter::WriteF32(float v) { WriteU32(std::bit_cast<uint32_t>(v)); }
void ByteWriter::WriteF64(double v) { WriteU64(std::bit_cast<uint64_t>(v)); }

}  // namespace csrbf
