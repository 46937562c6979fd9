// C++20 library pieces the library uses that the libc++ of Debian's
// Emscripten 3.1.6 (LLVM 13's) lacks, force-included (-include) into every
// file of the WebAssembly build only. Each is defined only when the standard
// library does not announce it, so a newer Emscripten ignores this file.
#ifndef CSRBF_WASM_COMPAT_CXX20_H_
#define CSRBF_WASM_COMPAT_CXX20_H_

#ifdef __cplusplus
#include <version>

#if !defined(__cpp_lib_bit_cast)
#include <type_traits>
namespace std {
// The compiler's builtin is exactly std::bit_cast ([bit.cast]).
template <class To, class From>
  requires(sizeof(To) == sizeof(From) && is_trivially_copyable_v<To> &&
           is_trivially_copyable_v<From>)
constexpr To bit_cast(const From& from) noexcept {
  return __builtin_bit_cast(To, from);
}
}  // namespace std
#endif

#endif  // __cplusplus
#endif  // CSRBF_WASM_COMPAT_CXX20_H_
