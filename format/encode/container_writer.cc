// spec §2-§3: the container writer (encoder side; the reader is
// format/container.cc).
#include <cstring>
#include <string>
#include <vector>

#include "csrbf/container.h"
#include "format/api_guard.h"
#include "format/chunk_crc.h"

namespace csrbf {

ByteSink AppendTo(Bytes* out) {
  return [out](ByteView b) {
    out->insert(out->end(), b.begin(), b.end());
    return Status::Ok();
  };
}

Status ContainerWriter::Emit(ChunkTag tag, ByteView payload) {
  if (payload.size() > kSpecMaxChunkPayload)
    return Status(ErrorCode::kLimitExceeded,
                  "chunk " + TagName(tag) + " payload of " + std::to_string(payload.size()) +
                      " bytes exceeds the format maximum of 2^30");
  uint8_t head[kChunkHeaderSize];
  StoreLE32(head, tag);
  StoreLE32(head + 4, uint32_t(payload.size()));
  uint8_t crc[4];
  StoreLE32(crc, ChunkCrc(head, payload));
  CSRBF_RETURN_IF_ERROR(sink_(ByteView(head, sizeof head)));
  if (!payload.empty()) CSRBF_RETURN_IF_ERROR(sink_(payload));
  CSRBF_RETURN_IF_ERROR(sink_(ByteView(crc, sizeof crc)));
  written_ += kChunkHeaderSize + payload.size() + kChunkTrailerSize;
  return Status::Ok();
}

Status ContainerWriter::WriteHeader(const Header& header) {
  return GuardApi("ContainerWriter::WriteHeader", [&] { return WriteHeaderUnguarded(header); });
}

Status ContainerWriter::WriteChunk(ChunkTag tag, ByteView payload) {
  return GuardApi("ContainerWriter::WriteChunk", [&] { return WriteChunkUnguarded(tag, payload); });
}

Status ContainerWriter::Finish() {
  return GuardApi("ContainerWriter::Finish", [&] { return FinishUnguarded(); });
}

Status ContainerWriter::WriteHeaderUnguarded(const Header& header) {
  if (have_header_) return Status(ErrorCode::kInvalidArgument, "container: header written twice");
  CSRBF_RETURN_IF_ERROR(ValidateHeader(header, Limits()).WithContext("container writer"));
  uint8_t pre[kPreambleSize];
  std::memcpy(pre, kMagic.data(), kMagic.size());
  pre[8] = uint8_t(kFormatMajor);
  pre[9] = uint8_t(kFormatMajor >> 8);
  pre[10] = uint8_t(kFormatMinor);
  pre[11] = uint8_t(kFormatMinor >> 8);
  CSRBF_RETURN_IF_ERROR(sink_(ByteView(pre, sizeof pre)));
  written_ += sizeof pre;
  header_ = header;
  have_header_ = true;
  Bytes payload = SerializeHeader(header);
  return Emit(kTagHead, payload);
}

Status ContainerWriter::WriteChunkUnguarded(ChunkTag tag, ByteView payload) {
  if (!have_header_ || done_)
    return Status(ErrorCode::kInvalidArgument,
                  "container: chunk " + TagName(tag) + (done_ ? " after DONE" : " before HEAD"));
  if (IsOptionalTag(tag)) return Emit(tag, payload);
  std::vector<ChunkTag> order = StreamOrder(header_);
  if (next_stream_ >= order.size() || order[next_stream_] != tag)
    return Status(ErrorCode::kInvalidArgument,
                  "container: chunk " + TagName(tag) + " out of spec order (expected " +
                      (next_stream_ < order.size() ? TagName(order[next_stream_]) : "DONE") + ")");
  ++next_stream_;
  uint64_t min = MinStreamPayload(header_.point_count);
  if (payload.size() >= min) return Emit(tag, payload);
  Bytes padded(payload.begin(), payload.end());  // spec §3.4 zero padding
  padded.resize(min, 0);
  return Emit(tag, padded);
}

Status ContainerWriter::FinishUnguarded() {
  if (!have_header_ || done_)
    return Status(ErrorCode::kInvalidArgument, "container: Finish without header or twice");
  std::vector<ChunkTag> order = StreamOrder(header_);
  if (next_stream_ != order.size())
    return Status(ErrorCode::kInvalidArgument,
                  "container: Finish before chunk " + TagName(order[next_stream_]));
  done_ = true;
  return Emit(kTagDone, {});
}

}  // namespace csrbf
