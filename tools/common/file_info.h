// What a decoded .csrbf file holds, as the fields of `csrbf-info --json`
// (README, "--json"): shared by csrbf-info and the Python binding's
// Decoded.info, so both report the same keys and values.
#ifndef CSRBF_TOOLS_FILE_INFO_H_
#define CSRBF_TOOLS_FILE_INFO_H_

#include <vector>

#include "csrbf/container.h"
#include "csrbf/decoder.h"
#include "csrbf/vec3.h"
#include "tools/common/json_writer.h"

namespace csrbf::tools {

// The decoded surface points with coincident ones merged (the first of each
// kept, in index order), for the kd-trees that measure against them: a file
// may put many points in one place (a zero bbox extent is valid), and a
// kd-tree query among coincident points tests every one of them.
struct DistinctPoints {
  std::vector<Vec3> positions, normals;
  size_t coincident = 0;  // decoded points dropped as repeats
};
DistinctPoints DistinctDecodedPoints(const DecodedFile& f);

// The recommended support of the decoded points (fit/include/csrbf/support_size.h),
// 0 when it cannot be computed (fewer than 2 points, or coincident points,
// which an encoder never writes): sigma over it is the encoder's beta.
double DecodedRecommendedSupport(const DecodedFile& f, const DistinctPoints& distinct);

// Writes every field of csrbf-info --json except the --psnr quality fields:
// format, kernel, counts, sigma, delta, support and beta, quantization,
// coefficient coding, bounding box, sizes, `chunks` (how many the file
// holds) and one `streams` object per chunk kind (the streams, meta, and
// "other" for optional chunks of unknown tags) with its bytes, bits per
// point, CRC status and number of chunks, summed over repeated chunks.
// `listing` is ListChunks of the bytes `f` was decoded from.
void WriteFileInfoFields(JsonWriter& j, const DecodedFile& f, const ContainerSummary& listing);

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_FILE_INFO_H_
