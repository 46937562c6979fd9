cmake_minimum_required(VERSION 3.25)
project(csrbfcodec VERSION 0.1.0 DESCRIPTION "CSRBF implicit-surface point-set codec" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Module objects go into both the static and the shared library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CSRBF_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(CSRBF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CSRBF_BUILD_TOOLS "Build csrbf-enc, csrbf-dec, csrbf-info" ON)
option(CSRBF_BUILD_BENCHMARKS "Build csrbf-bench and the Google Benchmark throughput benchmarks (needs CSRBF_BUILD_TOOLS)" ON)
option(CSRBF_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(CSRBF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Under emcmake: only the decoder modules, as csrbf.js + csrbf.wasm and the
# viewer page (wasm/, web/; scripts/build-web.sh).
option(CSRBF_WASM "Build the WebAssembly decoder and the viewer page instead (needs emcmake)" OFF)
option(CSRBF_PYTHON "Build the Python module csrbf (python/; needs pybind11-dev)" OFF)

# Determinism (spec §5.1): the decoder must rebuild the encoder's floats bit for
# bit, so no contraction of a*b+c into FMA and no fast-math anywhere.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)
if(CSRBF_WERROR)
  add_compile_options(-Werror)
endif()
# The decoder modules (csrbf_add_module ... DECODER) read hostile bytes: every
# narrowing or change of sign of a count or a length must be bounded or
# explicit, and no name may hide another. In C++, gcc's -Wconversion leaves
# signedness to -Wsign-conversion (Clang's implies it).
set(CSRBF_DECODER_WARNINGS -Wshadow -Wconversion -Wsign-conversion)
if(CSRBF_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CSRBF_BUILD_FUZZERS needs clang (CXX=clang++-14)")
  endif()
  # Instrument the library for coverage; the fuzz executables add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CSRBF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Whatever else sets the flags (a user, a toolchain file, a compiler's
# defaults), a build that would break bit-exact decoding fails: fp_guard.h in
# every module source, and a probe run before the modules compile
# (DEVELOPERS.md, "Floating-point guard").
include(format/fp_guard/fp_guard.cmake)
csrbf_add_fp_check()

if(CSRBF_WASM)
  include(wasm/dependencies.cmake)  # zstd for the browser; no Eigen, no nanoflann
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(nanoflann REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
endif()

include(GNUInstallDirs)

# Public headers live in each module's include/ folder. The library's own
# tools see them all (at csrbf/*.h); only the small API below installs, as
# include/csrbf/*.h and the C API's as include/csrbf.h: the encoder, the
# decoder, the implicit function, Status, and the value types and options
# they name. The stream-level coders, the fitter's parts, the PLY and mesh
# helpers and every internal header stay inside the project.
set(CSRBF_INSTALLED_HEADERS
  format/include/csrbf/bytes.h format/include/csrbf/container.h format/include/csrbf/header.h
  format/include/csrbf/limits.h format/include/csrbf/status.h format/include/csrbf/vec3.h
  codec/include/csrbf/coding_options.h codec/include/csrbf/decoder.h
  codec/include/csrbf/encoder.h
  fit/implicit/include/csrbf/exact_error.h fit/implicit/include/csrbf/implicit.h
  fit/implicit/include/csrbf/mesh.h
  fit/include/csrbf/least_squares_options.h)
set(CSRBF_PUBLIC_INCLUDE_DIRS
  ${PROJECT_SOURCE_DIR}/format/include
  ${PROJECT_SOURCE_DIR}/codec/include
  ${PROJECT_SOURCE_DIR}/fit/implicit/include
  ${PROJECT_SOURCE_DIR}/fit/include
  ${PROJECT_SOURCE_DIR}/capi/include)

# csrbf_header_tree(<target> <header>...)
# Makes the headers (paths from the project root) includable as the sources
# include them, and nothing else: symbolic links in build/header_trees/<target>,
# a header under an include/ folder at the path after it (csrbf/decoder.h,
# csrbf.h), any other at its root-relative path (codec/geom/normal_model.h).
# The tree is the INTERFACE include folder of <target>.
function(csrbf_header_tree target)
  set(tree ${PROJECT_BINARY_DIR}/header_trees/${target})
  file(REMOVE_RECURSE ${tree})
  foreach(h IN LISTS ARGN)
    if(h MATCHES "(^|/)include/(.*)$")
      set(rel ${CMAKE_MATCH_2})
    else()
      set(rel ${h})
    endif()
    get_filename_component(d ${tree}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${d})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${h} ${tree}/${rel} SYMBOLIC)
  endforeach()
  file(MAKE_DIRECTORY ${tree})
  target_include_directories(${target} INTERFACE "$<BUILD_INTERFACE:${tree}>")
endfunction()

# csrbf_add_module(<name> DIR <folder> [DECODER] [HEADERS <public headers>...]
#                  [PUBLIC <deps>...] [PRIVATE <deps>...])
# One OBJECT library from every .cc in <folder> (not recursive). DECODER marks
# the module as part of the decoder-only library. Its headers are the public
# ones listed (root-relative paths) and the internal <folder>/*.h; deps are
# other modules (by name: their headers) or imported targets (Eigen3::Eigen,
# ...), PUBLIC when the module's headers include them, PRIVATE when only its
# sources do. A module sees only its own headers and its deps' (target
# <name>_headers, PUBLIC deps passed on), so an include of a module it does
# not declare fails to compile. The combined libraries take the objects of
# every module (any order).
function(csrbf_add_module name)
  cmake_parse_arguments(M "DECODER" "DIR" "HEADERS;PUBLIC;PRIVATE" ${ARGN})
  if(CSRBF_WASM AND NOT M_DECODER)
    return()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${M_DIR}/*.cc)
  if(NOT srcs)  # a module not written yet still configures
    set(srcs ${PROJECT_BINARY_DIR}/empty_module_${name}.cc)
    file(WRITE ${srcs} "// placeholder: ${M_DIR} has no sources yet\n")
  endif()
  file(GLOB internal RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/${M_DIR}/*.h)
  add_library(${name}_headers INTERFACE)
  csrbf_header_tree(${name}_headers ${M_HEADERS} ${internal})
  foreach(scope PUBLIC PRIVATE)
    set(deps_${scope} "")
    foreach(d IN LISTS M_${scope})
      if(d MATCHES "::")
        list(APPEND deps_${scope} ${d})
      else()
        list(APPEND deps_${scope} ${d}_headers)
      endif()
    endforeach()
  endforeach()
  target_link_libraries(${name}_headers INTERFACE ${deps_PUBLIC})
  add_library(${name} OBJECT ${srcs})
  target_link_libraries(${name} PUBLIC ${name}_headers PRIVATE ${deps_PRIVATE})
  csrbf_fp_guard(${name})
  set_property(GLOBAL APPEND PROPERTY CSRBF_ALL_MODULES ${name})
  if(M_DECODER)
    target_compile_options(${name} PRIVATE ${CSRBF_DECODER_WARNINGS})
    set_property(GLOBAL APPEND PROPERTY CSRBF_DECODER_MODULES ${name})
  endif()
endfunction()

add_subdirectory(format)
add_subdirectory(codec)
add_subdirectory(fit)
# The C API is not in the WebAssembly module, whose wasm/exports.cc has
# functions of the same names for wasm/api.js.
if(NOT CSRBF_WASM)
  add_subdirectory(capi)
endif()

# The installed libraries: libcsrbfcodec.a, libcsrbfcodec.so, and the
# decoder-only libcsrbfcodec_dec.a (no fitter, no Eigen at link time).
get_property(CSRBF_ALL_MODULES GLOBAL PROPERTY CSRBF_ALL_MODULES)
get_property(CSRBF_DECODER_MODULES GLOBAL PROPERTY CSRBF_DECODER_MODULES)
set(all_objects "")
foreach(m IN LISTS CSRBF_ALL_MODULES)
  list(APPEND all_objects $<TARGET_OBJECTS:${m}>)
endforeach()
set(dec_objects "")
foreach(m IN LISTS CSRBF_DECODER_MODULES)
  list(APPEND dec_objects $<TARGET_OBJECTS:${m}>)
endforeach()
if(CSRBF_WASM)
  add_subdirectory(wasm)  # builds from ${dec_objects}
  return()
endif()

add_library(csrbfcodec STATIC ${all_objects})
add_library(csrbfcodec_shared SHARED ${all_objects})
set_target_properties(csrbfcodec_shared PROPERTIES OUTPUT_NAME csrbfcodec
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(csrbfcodec_dec STATIC ${dec_objects})
foreach(t csrbfcodec csrbfcodec_shared csrbfcodec_dec)
  target_include_directories(${t} PUBLIC
    "$<BUILD_INTERFACE:${CSRBF_PUBLIC_INCLUDE_DIRS}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  target_compile_features(${t} PUBLIC cxx_std_20)
endforeach()
# zstd is the only compiled dependency; header-only Eigen and nanoflann are
# used inside .cc files and never appear in public headers.
target_link_libraries(csrbfcodec PUBLIC "$<BUILD_INTERFACE:PkgConfig::ZSTD>" "$<INSTALL_INTERFACE:zstd>")
target_link_libraries(csrbfcodec_shared PRIVATE PkgConfig::ZSTD)
target_link_libraries(csrbfcodec_dec PUBLIC "$<BUILD_INTERFACE:PkgConfig::ZSTD>" "$<INSTALL_INTERFACE:zstd>")
add_library(csrbfcodec::csrbfcodec ALIAS csrbfcodec)

# For tests and benchmarks only (never installed, never linked by the tools
# or the library): every module's headers, internal ones included, at their
# root-relative paths, and the header-only dependencies they use.
add_library(csrbfcodec_internal INTERFACE)
foreach(m IN LISTS CSRBF_ALL_MODULES)
  target_link_libraries(csrbfcodec_internal INTERFACE ${m}_headers)
endforeach()
target_link_libraries(csrbfcodec_internal INTERFACE Eigen3::Eigen nanoflann::nanoflann)

if(CSRBF_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(CSRBF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CSRBF_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(fuzz)
add_subdirectory(wasm)  # natively: the benchmark that times the module's C++ side

# --- install: headers, libraries, tools, CMake package, pkg-config files ---
foreach(h IN LISTS CSRBF_INSTALLED_HEADERS)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/csrbf)
endforeach()
install(FILES capi/include/csrbf.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS csrbfcodec csrbfcodec_shared csrbfcodec_dec EXPORT csrbfcodecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT csrbfcodecTargets NAMESPACE csrbfcodec::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csrbfcodec)
include(CMakePackageConfigHelpers)
configure_package_config_file(scripts/csrbfcodecConfig.cmake.in
  ${PROJECT_BINARY_DIR}/csrbfcodecConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csrbfcodec)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/csrbfcodecConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/csrbfcodecConfig.cmake
  ${PROJECT_BINARY_DIR}/csrbfcodecConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csrbfcodec)
# The .pc file finds its prefix from its own location, so an install moved to
# another prefix (or installed with --prefix) still works.
file(RELATIVE_PATH CSRBF_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
foreach(pc csrbfcodec csrbfcodec_dec)
  configure_file(scripts/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
