#include "csrbf/status.h"

#include <string>

#include "format/api_guard.h"

namespace csrbf {

std::string_view ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kNeedMoreInput: return "need more input";
    case ErrorCode::kTruncated: return "truncated";
    case ErrorCode::kBadMagic: return "bad magic";
    case ErrorCode::kUnsupportedVersion: return "unsupported version";
    case ErrorCode::kUnsupportedFeature: return "unsupported feature";
    case ErrorCode::kCorrupt: return "corrupt";
    case ErrorCode::kChecksumMismatch: return "checksum mismatch";
    case ErrorCode::kLimitExceeded: return "limit exceeded";
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kOutOfMemory: return "out of memory";
    case ErrorCode::kIoError: return "i/o error";
    case ErrorCode::kNumericalFailure: return "numerical failure";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  std::string s(ErrorCodeName(code_));
  s += ": ";
  s += message_;
  if (has_offset()) {
    s += " (at byte ";
    s += std::to_string(offset_);
    s += ")";
  }
  return s;
}

Status Status::WithContext(std::string_view context) const {
  if (ok()) return *this;
  std::string m(context);
  m += ": ";
  m += message_;
  return Status(code_, std::move(m), offset_);
}

Status OutOfMemoryStatus(std::string_view where) noexcept {
  try {
    std::string m(where);
    m += ": out of memory";
    return Status(ErrorCode::kOutOfMemory, std::move(m));
  } catch (...) {
    return Status(ErrorCode::kOutOfMemory, "out of memory");  // fits in the string itself
  }
}

Status InternalErrorStatus(std::string_view where, const char* what) noexcept {
  try {
    std::string m(where);
    m += ": internal error (please report): ";
    m += what;
    return Status(ErrorCode::kInternal, std::move(m));
  } catch (...) {
    return Status(ErrorCode::kInternal, "internal");
  }
}

}  // namespace csrbf
