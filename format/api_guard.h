// Internal, header-only: where exceptions become Status values.
//
// The library reports every error as a Status (format/include/csrbf/
// status.h), but the standard library it uses reports allocation failure by
// throwing (std::bad_alloc, or std::length_error for a size no container can
// hold). Each public entry point that returns a Status or a Result runs its
// body through GuardApi, once, at the top: an exception then comes back as
// kOutOfMemory (the two above) or kInternal (anything else: a bug), with the
// entry point's name, instead of unwinding into the caller. Threads started
// by the library hand their exceptions back to the calling thread
// (format/parallel.h), so they reach the guard too.
#ifndef CSRBF_FORMAT_API_GUARD_H_
#define CSRBF_FORMAT_API_GUARD_H_

#include <new>
#include <stdexcept>
#include <string_view>

#include "csrbf/status.h"

namespace csrbf {

// "<where>: out of memory" (kOutOfMemory), and "<where>: internal error:
// <what>" (kInternal). Never throw: when even the message cannot be
// allocated, the message is a short constant.
Status OutOfMemoryStatus(std::string_view where) noexcept;
Status InternalErrorStatus(std::string_view where, const char* what) noexcept;

// Runs body() (returning Status or Result<T>) and maps what it throws.
template <typename Body>
auto GuardApi(std::string_view where, Body&& body) noexcept -> decltype(body()) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return OutOfMemoryStatus(where);
  } catch (const std::length_error&) {
    return OutOfMemoryStatus(where);
  } catch (const std::exception& e) {
    return InternalErrorStatus(where, e.what());
  } catch (...) {
    return InternalErrorStatus(where, "unknown exception");
  }
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_API_GUARD_H_
