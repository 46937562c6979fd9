// spec §3.3: the CRC-32C of a chunk, over tag, length and payload; shared by
// the container reader (container.cc) and writer (encode/container_writer.cc).
#ifndef CSRBF_FORMAT_CHUNK_CRC_H_
#define CSRBF_FORMAT_CHUNK_CRC_H_

#include <cstdint>

#include "csrbf/bytes.h"
#include "csrbf/container.h"
#include "csrbf/crc32c.h"

namespace csrbf {

inline uint32_t ChunkCrc(const uint8_t* chunk_header, ByteView payload) {
  return Crc32c(payload, Crc32c(ByteView(chunk_header, kChunkHeaderSize)));
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_CHUNK_CRC_H_
