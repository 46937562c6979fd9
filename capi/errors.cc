// Statuses and the thread-local last error of the C API (csrbf.h, "ERROR
// DETAILS").
#include <algorithm>
#include <cstring>
#include <string_view>

#include "capi/capi_internal.h"
#include "csrbf/status.h"

namespace csrbf::capi {
namespace {

// csrbf_status is csrbf::ErrorCode (spec §11.2) value for value.
#define CSRBF_SAME_CODE(c, e) static_assert(int(c) == int(ErrorCode::e))
CSRBF_SAME_CODE(CSRBF_OK, kOk);
CSRBF_SAME_CODE(CSRBF_NEED_MORE_INPUT, kNeedMoreInput);
CSRBF_SAME_CODE(CSRBF_TRUNCATED, kTruncated);
CSRBF_SAME_CODE(CSRBF_BAD_MAGIC, kBadMagic);
CSRBF_SAME_CODE(CSRBF_UNSUPPORTED_VERSION, kUnsupportedVersion);
CSRBF_SAME_CODE(CSRBF_UNSUPPORTED_FEATURE, kUnsupportedFeature);
CSRBF_SAME_CODE(CSRBF_CORRUPT, kCorrupt);
CSRBF_SAME_CODE(CSRBF_CHECKSUM_MISMATCH, kChecksumMismatch);
CSRBF_SAME_CODE(CSRBF_LIMIT_EXCEEDED, kLimitExceeded);
CSRBF_SAME_CODE(CSRBF_INVALID_ARGUMENT, kInvalidArgument);
CSRBF_SAME_CODE(CSRBF_OUT_OF_MEMORY, kOutOfMemory);
CSRBF_SAME_CODE(CSRBF_IO_ERROR, kIoError);
CSRBF_SAME_CODE(CSRBF_NUMERICAL_FAILURE, kNumericalFailure);
#undef CSRBF_SAME_CODE
static_assert(CSRBF_NO_OFFSET == Status::kNoOffset);

// A fixed buffer, not a std::string: recording an out-of-memory error must
// not allocate, and a trivially destructible thread_local needs no
// per-thread destructor.
struct LastError {
  char message[1024];
  uint64_t offset;
};
thread_local LastError last_error = {{0}, CSRBF_NO_OFFSET};

}  // namespace

csrbf_status Record(ErrorCode code, std::string_view message, std::string_view detail,
                    uint64_t offset) noexcept {
  const bool failed = code != ErrorCode::kOk && code != ErrorCode::kNeedMoreInput;
  size_t n = 0;
  if (failed) {
    for (std::string_view part : {message, detail}) {
      const size_t take = std::min(part.size(), sizeof(last_error.message) - 1 - n);
      if (take > 0) std::memcpy(last_error.message + n, part.data(), take);  // data() may be null
      n += take;
    }
  }
  last_error.message[n] = '\0';
  last_error.offset = failed ? offset : CSRBF_NO_OFFSET;
  return static_cast<csrbf_status>(code);
}

csrbf_status Record(const Status& s) noexcept {
  return Record(s.code(), s.message(), {}, s.offset());
}

}  // namespace csrbf::capi

extern "C" {

const char* csrbf_status_name(csrbf_status status) {
  const int value = csrbf::capi::EnumValue(status);
  // ErrorCodeName returns views of string literals, hence NUL-terminated.
  return csrbf::ErrorCodeName(static_cast<csrbf::ErrorCode>(value)).data();
}

const char* csrbf_last_error_message(void) { return csrbf::capi::last_error.message; }

uint64_t csrbf_last_error_offset(void) { return csrbf::capi::last_error.offset; }

}  // extern "C"
