// Library and format versions (csrbf.h, "VERSIONS").
#include <string_view>

#include "capi/capi_internal.h"
#include "csrbf/container.h"

#define CSRBF_STRINGIFY_(x) #x
#define CSRBF_STRINGIFY(x) CSRBF_STRINGIFY_(x)

namespace {

constexpr std::string_view kHeaderVersion =
    CSRBF_STRINGIFY(CSRBF_VERSION_MAJOR) "." CSRBF_STRINGIFY(
        CSRBF_VERSION_MINOR) "." CSRBF_STRINGIFY(CSRBF_VERSION_PATCH);

// The header's version macros must follow project(VERSION) in CMakeLists.txt,
// which capi/CMakeLists.txt passes in.
static_assert(kHeaderVersion == CSRBF_PROJECT_VERSION,
              "update the CSRBF_VERSION_* macros of capi/include/csrbf.h");

}  // namespace

extern "C" {

unsigned csrbf_version_number(void) { return CSRBF_VERSION_NUMBER; }

const char* csrbf_version_string(void) { return kHeaderVersion.data(); }  // a literal

unsigned csrbf_format_version_major(void) { return csrbf::kFormatMajor; }

unsigned csrbf_format_version_minor(void) { return csrbf::kFormatMinor; }

}  // extern "C"
