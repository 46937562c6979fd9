#include "csrbf/container.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "csrbf/crc32c.h"
#include "format/api_guard.h"
#include "format/chunk_crc.h"
#include "format/iterator_at.h"

namespace csrbf {

std::string TagName(ChunkTag tag) {
  char s[5] = {char(tag), char(tag >> 8), char(tag >> 16), char(tag >> 24), 0};
  bool printable = true;
  for (int i = 0; i < 4; ++i) printable &= (s[i] >= 0x20 && s[i] < 0x7F);
  if (printable) return s;
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%08x", tag);
  return hex;
}

std::vector<ChunkTag> StreamOrder(const Header& h) {
  std::vector<ChunkTag> order = {kTagPositions, kTagNormals};
  if (h.offsurface_rule == OffSurfaceRule::kHalvings) order.push_back(kTagHalvings);
  order.push_back(kTagCoefficients);
  return order;
}

namespace {

bool IsKnownStreamTag(ChunkTag t) {
  return t == kTagPositions || t == kTagNormals || t == kTagHalvings || t == kTagCoefficients;
}

}  // namespace

// ---------------------------------------------------------------- reader

void ContainerReader::Push(ByteView data) {
  if (state_ == State::kFailed) return;
  // An allocation failure is reported by the next Next(), like any error.
  Status s = GuardApi("ContainerReader::Push", [&] {
    // Drop parsed bytes first so the buffer holds at most one chunk plus input.
    if (consumed_ > 0) {
      buffer_.erase(buffer_.begin(), IteratorAt(buffer_, consumed_));
      base_ += consumed_;
      consumed_ = 0;
    }
    buffer_.insert(buffer_.end(), data.begin(), data.end());
    return Status::Ok();
  });
  if (!s.ok()) (void)Fail(s);
}

Status ContainerReader::Fail(Status s) {
  state_ = State::kFailed;
  error_ = s;
  return s;
}

Result<ContainerEvent> ContainerReader::NeedMore(const char* what) {
  if (!closed_) return ContainerEvent::kNeedMoreInput;
  return Fail(Status(ErrorCode::kTruncated, std::string("file ends inside ") + what,
                     base_ + buffer_.size()));
}

ChunkTag ContainerReader::ExpectedStream() const {
  std::vector<ChunkTag> order = StreamOrder(header_);
  return next_stream_ < order.size() ? order[next_stream_] : kTagDone;
}

Result<ContainerEvent> ContainerReader::Next() {
  if (state_ == State::kFailed) return error_;
  auto event = GuardApi("ContainerReader::Next", [&] { return NextUnguarded(); });
  if (!event.ok() && state_ != State::kFailed) (void)Fail(event.status());
  return event;
}

Result<ContainerEvent> ContainerReader::NextUnguarded() {
  size_t avail = buffer_.size() - consumed_;
  const uint8_t* p = buffer_.data() + consumed_;
  uint64_t at = base_ + consumed_;

  if (state_ == State::kDone) {
    if (avail > 0)
      return Fail(Status(ErrorCode::kCorrupt, "trailing data after the DONE chunk", at));
    return ContainerEvent::kDone;
  }

  if (state_ == State::kPreamble) {
    // spec §2.1: reject a wrong magic as soon as the first differing byte arrives.
    size_t n = std::min(avail, kMagic.size());
    if (n > 0 && std::memcmp(p, kMagic.data(), n) != 0)  // p may be null when n == 0
      return Fail(Status(ErrorCode::kBadMagic, "not a .csrbf file (bad magic)", at));
    if (avail < kPreambleSize) return NeedMore("the preamble");
    uint16_t major = uint16_t(p[8] | p[9] << 8);
    minor_ = uint16_t(p[10] | p[11] << 8);
    if (major != kFormatMajor)
      return Fail(Status(ErrorCode::kUnsupportedVersion,
                         "format version " + std::to_string(major) + "." + std::to_string(minor_) +
                             " is not supported (this decoder reads format 1.x)",
                         at + 8));
    consumed_ += kPreambleSize;
    state_ = State::kHead;
    return NextUnguarded();
  }

  // spec §3.1: chunk framing.
  if (avail < kChunkHeaderSize) {
    if (avail == 0 && !closed_) return ContainerEvent::kNeedMoreInput;
    return NeedMore("a chunk header");
  }
  ChunkTag tag = LoadLE32(p);
  uint32_t length = LoadLE32(p + 4);
  if (length > limits_.max_chunk_payload || length > kSpecMaxChunkPayload)
    return Fail(Status(ErrorCode::kLimitExceeded,
                       "chunk " + TagName(tag) + " declares " + std::to_string(length) +
                           " payload bytes, above the limit of " +
                           std::to_string(std::min(limits_.max_chunk_payload, kSpecMaxChunkPayload)),
                       at + 4));
  // Structural checks that need only the chunk header come before buffering
  // the payload, so a wrong tag fails without waiting for its bytes.
  if (state_ == State::kHead && tag != kTagHead)
    return Fail(Status(ErrorCode::kCorrupt, "first chunk is " + TagName(tag) + ", not HEAD", at));
  if (state_ == State::kChunks && !IsOptionalTag(tag)) {
    ChunkTag expected = ExpectedStream();
    if (tag != expected) {
      if (tag == kTagHead || tag == kTagDone || IsKnownStreamTag(tag))
        return Fail(Status(ErrorCode::kCorrupt,
                           "chunk " + TagName(tag) + " out of order (expected " +
                               TagName(expected) + ")",
                           at));
      return Fail(Status(ErrorCode::kUnsupportedFeature,
                         "unknown mandatory chunk " + TagName(tag), at));
    }
    if (tag == kTagDone && length != 0)
      return Fail(Status(ErrorCode::kCorrupt, "DONE chunk has a non-empty payload", at + 4));
    if (tag != kTagDone && length < MinStreamPayload(header_.point_count))
      return Fail(Status(ErrorCode::kCorrupt,
                         "chunk " + TagName(tag) + " payload of " + std::to_string(length) +
                             " bytes is below the minimum ceil(N/8) = " +
                             std::to_string(MinStreamPayload(header_.point_count)),
                         at + 4));
  }
  size_t total = kChunkHeaderSize + size_t{length} + kChunkTrailerSize;
  if (avail < total) return NeedMore(("chunk " + TagName(tag)).c_str());

  ByteView payload(p + kChunkHeaderSize, length);
  uint32_t stored = LoadLE32(p + kChunkHeaderSize + length);
  if (stored != ChunkCrc(p, payload))
    return Fail(Status(ErrorCode::kChecksumMismatch,
                       "chunk " + TagName(tag) + " CRC-32C does not match its contents",
                       at + kChunkHeaderSize + length));
  consumed_ += total;
  chunk_ = ChunkView{tag, payload, at, at + kChunkHeaderSize};

  if (state_ == State::kHead) {
    auto h = ParseHeader(payload, minor_, limits_, at + kChunkHeaderSize);
    if (!h.ok()) return Fail(h.status());
    header_ = *h;
    state_ = State::kChunks;
    return ContainerEvent::kHeader;
  }
  if (IsOptionalTag(tag)) return ContainerEvent::kOptionalChunk;
  if (tag == kTagDone) {
    state_ = State::kDone;
    if (buffer_.size() - consumed_ > 0)
      return Fail(Status(ErrorCode::kCorrupt, "trailing data after the DONE chunk",
                         base_ + consumed_));
    return ContainerEvent::kDone;
  }
  ++next_stream_;
  return ContainerEvent::kChunk;
}

// ---------------------------------------------------------------- listing

namespace {

void ListChunksUnguarded(ByteView file, size_t max_chunks, ContainerSummary* summary) {
  ContainerSummary& s = *summary;
  if (file.size() < kPreambleSize || std::memcmp(file.data(), kMagic.data(), kMagic.size()) != 0) {
    s.problem = Status(ErrorCode::kBadMagic, "not a .csrbf file (bad magic)", 0);
    return;
  }
  s.format_major = uint16_t(file[8] | file[9] << 8);
  s.format_minor = uint16_t(file[10] | file[11] << 8);
  size_t pos = kPreambleSize;
  while (s.chunks.size() < max_chunks) {
    if (file.size() - pos < kChunkHeaderSize) {
      s.problem = Status(ErrorCode::kTruncated, "file ends before DONE", pos);
      return;
    }
    ChunkInfo c;
    c.tag = LoadLE32(file.data() + pos);
    c.payload_bytes = LoadLE32(file.data() + pos + 4);
    c.offset = pos;
    if (uint64_t{c.payload_bytes} + kChunkTrailerSize > file.size() - pos - kChunkHeaderSize) {
      s.problem = Status(ErrorCode::kTruncated,
                         "chunk " + TagName(c.tag) + " runs past the end of the file", pos);
      return;
    }
    ByteView payload(file.data() + pos + kChunkHeaderSize, c.payload_bytes);
    c.crc_ok = LoadLE32(payload.data() + payload.size()) == ChunkCrc(file.data() + pos, payload);
    if (!c.crc_ok && s.problem.ok())
      s.problem = Status(ErrorCode::kChecksumMismatch,
                         "chunk " + TagName(c.tag) + " CRC-32C does not match", pos);
    s.chunks.push_back(c);
    pos += kChunkHeaderSize + c.payload_bytes + kChunkTrailerSize;
    if (c.tag == kTagDone) {
      if (pos != file.size() && s.problem.ok())
        s.problem = Status(ErrorCode::kCorrupt, "trailing data after the DONE chunk", pos);
      return;
    }
  }
  if (s.problem.ok())
    s.problem = Status(ErrorCode::kLimitExceeded,
                       "more than " + std::to_string(max_chunks) + " chunks; the listing stops here",
                       pos);
}

}  // namespace

ContainerSummary ListChunks(ByteView file, size_t max_chunks) {
  ContainerSummary s;
  const Status guard = GuardApi("ListChunks", [&] {
    ListChunksUnguarded(file, max_chunks, &s);
    return Status::Ok();
  });
  if (!guard.ok()) s.problem = guard;
  return s;
}

}  // namespace csrbf
