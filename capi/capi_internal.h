// What the C API's translation units share: the handle types behind the
// opaque C structs, and the boundary every status-returning function goes
// through (exceptions caught, the thread's last error recorded).
#ifndef CSRBF_CAPI_CAPI_INTERNAL_H_
#define CSRBF_CAPI_CAPI_INTERNAL_H_

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include "csrbf.h"
#include "csrbf/decoder.h"
#include "csrbf/implicit.h"
#include "csrbf/mesh.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

// The C arrays of x y z doubles are the handles' own Vec3 arrays, read in
// place (positions, normals, centers, mesh vertices), and the C triangle
// array is the mesh's array of index triples.
static_assert(std::is_standard_layout_v<csrbf::Vec3> && sizeof(csrbf::Vec3) == 3 * sizeof(double) &&
              offsetof(csrbf::Vec3, y) == sizeof(double) &&
              offsetof(csrbf::Vec3, z) == 2 * sizeof(double));
static_assert(sizeof(std::array<uint32_t, 3>) == 3 * sizeof(uint32_t));

struct csrbf_decode_options {
  csrbf::DecodeOptions options;
};

struct csrbf_decoded {
  csrbf::DecodedFile file;
};

struct csrbf_stream {
  explicit csrbf_stream(const csrbf::DecodeOptions& options) : decoder(options) {}
  csrbf::StreamDecoder decoder;
  csrbf::Status error;    // the decoder's sticky error, for csrbf_stream_get_header
  bool finished = false;  // the result has been handed out by csrbf_stream_finish
};

struct csrbf_implicit {
  explicit csrbf_implicit(csrbf::Implicit f) : implicit(std::move(f)) {}
  csrbf::Implicit implicit;
};

struct csrbf_mesh {
  csrbf::TriangleMesh mesh;
};

namespace csrbf::capi {

// The int a C caller passed as an enum. C enums are ints and may hold any
// value; in C++ loading one outside the enumerators' range is undefined, so
// the argument's bits are read, never the enum.
template <typename Enum>
int EnumValue(const Enum& e) noexcept {
  std::underlying_type_t<Enum> v;
  std::memcpy(&v, &e, sizeof v);
  return static_cast<int>(v);
}

// Records a status as the calling thread's last error and returns its code.
// Allocates nothing, so it also serves to report an allocation failure.
csrbf_status Record(const Status& s) noexcept;
// The same from parts: the message is `message` followed by `detail`.
csrbf_status Record(ErrorCode code, std::string_view message, std::string_view detail = {},
                    uint64_t offset = CSRBF_NO_OFFSET) noexcept;

// Shorthand for the argument checks at the top of each function.
inline Status InvalidArgument(std::string_view what) {
  return Status(ErrorCode::kInvalidArgument, std::string(what));
}

// Runs `body` (returning a Status) at the C boundary: no exception escapes,
// and whatever the outcome, the thread's last error describes it.
template <typename Body>
csrbf_status Guarded(Body&& body) noexcept {
  try {
    return Record(body());
  } catch (const std::bad_alloc&) {
    return Record(ErrorCode::kOutOfMemory, "out of memory");
  } catch (const std::length_error&) {
    return Record(ErrorCode::kOutOfMemory, "out of memory: a size beyond the allocator's");
  } catch (const std::system_error& e) {  // std::thread could not start a worker
    return Record(ErrorCode::kOutOfMemory, "out of resources: ", e.what());
  } catch (const std::exception& e) {
    return Record(ErrorCode::kOutOfMemory, "internal error, unexpected exception: ", e.what());
  } catch (...) {
    return Record(ErrorCode::kOutOfMemory, "internal error, unexpected exception");
  }
}

// *out = a new default T (the option objects' create functions).
template <typename T>
csrbf_status CreateDefault(T** out) noexcept {
  return Guarded([&] {
    if (!out) return InvalidArgument("out is NULL");
    *out = new (std::nothrow) T();
    return *out ? Status::Ok() : Status(ErrorCode::kOutOfMemory, "out of memory");
  });
}

// Fills *out from a decoded header (csrbf_decoded_get_header, csrbf_stream_get_header).
Status CopyHeader(const Header& h, uint16_t format_minor, csrbf_header* out);

// The sizes of the first versions of the output structs. Fields are only
// appended, so callers compiled against these keep working: never change
// these numbers.
inline constexpr size_t kHeaderSizeV1 = 128;
inline constexpr size_t kEncodeReportSizeV1 = 104;

// Checks a caller's output struct (see "ABI STABILITY" in csrbf.h):
// kInvalidArgument when it is NULL or its struct_size is below the struct's
// first version.
template <typename T>
Status CheckSized(const T* out, size_t first_version, std::string_view what) {
  if (out == nullptr) return InvalidArgument(std::string(what) + " is NULL");
  if (out->struct_size < first_version) {
    return InvalidArgument(std::string(what) + "->struct_size is " +
                           std::to_string(out->struct_size) + ", below the " +
                           std::to_string(first_version) +
                           " bytes of the struct's first version (set it to sizeof)");
  }
  return Status::Ok();
}

// Copies a library-filled struct into the caller's, which is
// out->struct_size bytes: the fields both know are copied, a newer caller's
// unknown tail is zeroed. Fails as CheckSized.
template <typename T>
Status CopySized(const T& full, size_t first_version, T* out, std::string_view what) {
  CSRBF_RETURN_IF_ERROR(CheckSized(out, first_version, what));
  const size_t size = out->struct_size;
  auto* dst = reinterpret_cast<unsigned char*>(out);
  const auto* src = reinterpret_cast<const unsigned char*>(&full);
  const size_t skip = sizeof(out->struct_size);  // the caller's own field
  std::memcpy(dst + skip, src + skip, std::min(size, sizeof(T)) - skip);
  if (size > sizeof(T)) std::memset(dst + sizeof(T), 0, size - sizeof(T));
  return Status::Ok();
}

}  // namespace csrbf::capi

#endif  // CSRBF_CAPI_CAPI_INTERNAL_H_
