// CRC-32C (Castagnoli), the chunk checksum of spec §3.3.
//
// Polynomial 0x1EDC6F41 (reflected 0x82F63B78), initial value 0xFFFFFFFF, final
// XOR 0xFFFFFFFF, reflected input and output: the CRC of "123456789" is
// 0xE3069283. Software slicing-by-8; the checksum is not a hot path.
#ifndef CSRBF_CRC32C_H_
#define CSRBF_CRC32C_H_

#include <cstdint>

#include "csrbf/bytes.h"

namespace csrbf {

// CRC-32C of `data`. To checksum several pieces, pass the previous result as
// `crc`: Crc32c(b, Crc32c(a)) == Crc32c(a followed by b).
uint32_t Crc32c(ByteView data, uint32_t crc = 0);

}  // namespace csrbf

#endif  // CSRBF_CRC32C_H_
