// The canonical text dump of a decoded file (spec §12.2): every decoded value
// as the hex of its IEEE bit pattern, one per line, so that two decoders agree
// exactly when their dumps are byte-identical. Conformance vectors ship the
// expected dump; `csrbf-dec --dump` writes it.
#ifndef CSRBF_DUMP_H_
#define CSRBF_DUMP_H_

#include <string>

#include "csrbf/decoder.h"

namespace csrbf {

std::string CanonicalDump(const DecodedFile& file);

}  // namespace csrbf

#endif  // CSRBF_DUMP_H_
