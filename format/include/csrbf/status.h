// The one error type of libcsrbfcodec.
//
// Every fallible function returns a `Status` or a `Result<T>`; nothing is thrown
// across the public API and the library never prints or exits. Running out
// of memory is kOutOfMemory, like any other error. (The exceptions: the few
// functions that return a plain container or string, such as CanonicalDump
// or SerializeHeader, and the copy of a result object, can throw
// std::bad_alloc as the standard containers do; and Status's own message
// functions.) The innermost
// check picks the code and writes the message, so that a user sees what went
// wrong and where ("POSN payload: arithmetic decoder ran past the end at byte
// 412"), not a generic "decode failed".
//
// Error codes are part of the bitstream spec (spec/csrbf.md §11.2): their
// numeric values are stable and the tools map them to exit codes.
#ifndef CSRBF_STATUS_H_
#define CSRBF_STATUS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace csrbf {

// spec §11.2. Values are stable: never renumber, only append.
enum class ErrorCode : int {
  kOk = 0,
  kNeedMoreInput = 1,       // not fatal: a streaming reader wants more bytes
  kTruncated = 2,           // the input ended inside a structure
  kBadMagic = 3,            // not a .csrbf file
  kUnsupportedVersion = 4,  // format_major this reader does not implement
  kUnsupportedFeature = 5,  // a required feature bit or mandatory chunk unknown
  kCorrupt = 6,             // a value violates the spec
  kChecksumMismatch = 7,    // a chunk CRC32C does not match
  kLimitExceeded = 8,       // a count or size exceeds a spec or caller limit
  kInvalidArgument = 9,     // the caller passed something unusable
  kOutOfMemory = 10,
  kIoError = 11,            // a file or stream operation failed
  kNumericalFailure = 12,   // e.g. a singular or non-SPD system in the fitter
  kInternal = 13,           // a bug in the library (an unexpected exception)
};

// Human-readable name of a code, e.g. "checksum mismatch".
std::string_view ErrorCodeName(ErrorCode code);

class [[nodiscard]] Status {
 public:
  // Offset value meaning "no byte offset applies".
  static constexpr uint64_t kNoOffset = ~uint64_t{0};

  Status() = default;  // OK
  Status(ErrorCode code, std::string message, uint64_t offset = kNoOffset)
      : code_(code), message_(std::move(message)), offset_(offset) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // Byte offset in the input where the problem was found, or kNoOffset.
  uint64_t offset() const { return offset_; }
  bool has_offset() const { return offset_ != kNoOffset; }

  // One line: "<code name>: <message> (at byte <offset>)".
  std::string ToString() const;

  // Returns a copy with `context + ": "` prefixed to the message; keeps the code
  // and the offset. Used by outer layers to say which part of the file failed.
  Status WithContext(std::string_view context) const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
  uint64_t offset_ = kNoOffset;
};

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok()) {
      status_ = Status(ErrorCode::kInvalidArgument,
                       "internal: Result constructed from an OK status");
    }
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const {
    static const Status kOkStatus;
    return ok() ? kOkStatus : status_;
  }
  // Precondition: ok().
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace csrbf

#define CSRBF_STATUS_CONCAT_INNER_(a, b) a##b
#define CSRBF_STATUS_CONCAT_(a, b) CSRBF_STATUS_CONCAT_INNER_(a, b)

// Returns the Status of `expr` from the enclosing function if it is an error.
#define CSRBF_RETURN_IF_ERROR(expr)                  \
  do {                                               \
    ::csrbf::Status csrbf_status_tmp_ = (expr);      \
    if (!csrbf_status_tmp_.ok()) return csrbf_status_tmp_; \
  } while (0)

// `CSRBF_ASSIGN_OR_RETURN(auto x, Foo());` declares x from Foo()'s value or
// returns its Status.
#define CSRBF_ASSIGN_OR_RETURN(lhs, expr) \
  CSRBF_ASSIGN_OR_RETURN_IMPL_(CSRBF_STATUS_CONCAT_(csrbf_result_, __LINE__), lhs, expr)
// NOLINTBEGIN(bugprone-macro-parentheses): `tmp` is a name and `lhs` a
// declaration; parentheses would not compile.
#define CSRBF_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                 \
  if (!tmp.ok()) return tmp.status();                \
  lhs = std::move(tmp).value()
// NOLINTEND(bugprone-macro-parentheses)

#endif  // CSRBF_STATUS_H_
