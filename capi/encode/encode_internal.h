// The handle behind csrbf_encode_options, shared by the encoder half of the
// C API.
#ifndef CSRBF_CAPI_ENCODE_ENCODE_INTERNAL_H_
#define CSRBF_CAPI_ENCODE_ENCODE_INTERNAL_H_

#include <cstdint>

#include "csrbf/encoder.h"

struct csrbf_encode_options {
  csrbf::EncodeOptions options;
  // Set: EncodeToTarget with this goal instead of Encode (at most one is > 0).
  double target_psnr_db = 0;
  uint64_t target_bytes = 0;
};

#endif  // CSRBF_CAPI_ENCODE_ENCODE_INTERNAL_H_
