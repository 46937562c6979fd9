// What a decoded .csrbf file holds, as the fields of `csrbf-info --json`
// (README, "--json"): shared by csrbf-info and the Python binding's
// Decoded.info, so both report the same keys and values.
#ifndef CSRBF_TOOLS_FILE_INFO_H_
#define CSRBF_TOOLS_FILE_INFO_H_

#include "csrbf/container.h"
#include "csrbf/decoder.h"
#include "tools/common/json_writer.h"

namespace csrbf::tools {

// The recommended support of the decoded points (fit/include/csrbf/support_size.h),
// 0 when it cannot be computed (fewer than 2 points): sigma over it is the
// encoder's beta.
double DecodedRecommendedSupport(const DecodedFile& f);

// Writes every field of csrbf-info --json except the --psnr quality fields:
// format, kernel, counts, sigma, delta, support and beta, quantization,
// coefficient coding, bounding box, sizes, and one `streams` object per chunk
// kind with its bytes, bits per point and CRC status. `listing` is
// ListChunks of the bytes `f` was decoded from.
void WriteFileInfoFields(JsonWriter& j, const DecodedFile& f, const ContainerSummary& listing);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_FILE_INFO_H_
