// The two halves of the encoder, shared by Encode and EncodeToTarget:
// choosing which points to keep (curvature + eq. 9), and encoding a chosen
// subset (quantize, code geometry, fit on the decoded geometry, code
// coefficients, measure).
#ifndef CSRBF_CODEC_ENCODE_PIPELINE_H_
#define CSRBF_CODEC_ENCODE_PIPELINE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/encoder.h"

namespace csrbf::encode_internal {

Status ValidateEncodeInput(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           const EncodeOptions& opt);

// Subsamples with the options' targets (or to minimal density when
// `to_minimal_density`). *removal_order gets the removed points in removal
// order, so any prefix of its reverse extends `kept` into a nested level of
// detail. Fills the report's subsampling fields.
Result<std::vector<uint32_t>> ChooseKept(std::span<const Vec3> positions,
                                         std::span<const Vec3> normals, const EncodeOptions& opt,
                                         bool to_minimal_density,
                                         std::vector<uint32_t>* removal_order, EncodeReport* rep);

// Encodes the input points listed in `kept` (indices into positions).
Result<Bytes> EncodeKept(std::span<const Vec3> positions, std::span<const Vec3> normals,
                         std::span<const uint32_t> kept, const EncodeOptions& opt,
                         EncodeReport* rep);

}  // namespace csrbf::encode_internal

#endif  // CSRBF_CODEC_ENCODE_PIPELINE_H_
