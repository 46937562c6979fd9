#include "csrbf/bytes.h"

#include <bit>
#include <cstring>
#include <string>

namespace csrbf {

Status ByteReader::Error(ErrorCode code, std::string_view message) const {
  std::string m(what_);
  m += ": ";
  m += message;
  return Status(code, std::move(m), offset());
}

Status ByteReader::Need(size_t n) const {
  if (remaining() >= n) return Status::Ok();
  return Error(ErrorCode::kTruncated, "needs " + std::to_string(n) + " more bytes, " +
                                          std::to_string(remaining()) + " left");
}

Result<uint8_t> ByteReader::ReadU8() {
  CSRBF_RETURN_IF_ERROR(Need(1));
  return data_[pos_++];
}

Result<uint16_t> ByteReader::ReadU16() {
  CSRBF_RETURN_IF_ERROR(Need(2));
  uint16_t v = uint16_t(data_[pos_] | data_[pos_ + 1] << 8);
  pos_ += 2;
  return v;
}

Result<uint32_t> ByteReader::ReadU32() {
  CSRBF_RETURN_IF_ERROR(Need(4));
  uint32_t v = LoadLE32(data_.data() + pos_);
  pos_ += 4;
  return v;
}

Result<uint64_t> ByteReader::ReadU64() {
  CSRBF_RETURN_IF_ERROR(Need(8));
  uint64_t v = uint64_t{LoadLE32(data_.data() + pos_)} |
               uint64_t{LoadLE32(data_.data() + pos_ + 4)} << 32;
  pos_ += 8;
  return v;
}

Result<float> ByteReader::ReadF32() {
  CSRBF_ASSIGN_OR_RETURN(uint32_t bits, ReadU32());
  return std::bit_cast<float>(bits);
}

Result<double> ByteReader::ReadF64() {
  CSRBF_ASSIGN_OR_RETURN(uint64_t bits, ReadU64());
  return std::bit_cast<double>(bits);
}

Result<ByteView> ByteReader::ReadBytes(size_t n) {
  CSRBF_RETURN_IF_ERROR(Need(n));
  ByteView v = data_.subspan(pos_, n);
  pos_ += n;
  return v;
}

Status ByteReader::Skip(size_t n) {
  CSRBF_RETURN_IF_ERROR(Need(n));
  pos_ += n;
  return Status::Ok();
}

}  // namespace csrbf
