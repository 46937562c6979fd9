find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own headers (tests/*/*.h) at their root-relative paths, and the
# library's internals (csrbfcodec_internal), which tests may reach into.
file(GLOB test_headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.h)
add_library(csrbf_test_headers INTERFACE)
csrbf_header_tree(csrbf_test_headers ${test_headers})
target_link_libraries(csrbf_test_headers INTERFACE csrbfcodec_internal)
if(TARGET csrbf_tool_common_headers)  # the tools' header-only helpers (adaptive_blob.h)
  target_link_libraries(csrbf_test_headers INTERFACE csrbf_tool_common_headers)
endif()

# csrbf_add_test_suite(<name> DIR <folder> MODULES <object libs>...)
# One GoogleTest binary from every *_test.cc in <folder>, linked against the
# listed module object libraries (list every module whose objects it needs).
function(csrbf_add_test_suite name)
  cmake_parse_arguments(T "" "DIR" "MODULES;LINK" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${T_DIR}/*.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${T_MODULES} ${T_LINK} csrbf_test_headers
    GTest::gtest_main GTest::gmock)
  # Tests find ../shared/data and spec/vectors through these.
  target_compile_definitions(${name} PRIVATE
    CSRBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CSRBF_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

csrbf_add_test_suite(format_tests DIR format MODULES csrbf_format csrbf_format_encode)
# Entropy coder, positions, normals (spec §6-§9).
csrbf_add_test_suite(codec_tests DIR codec
  MODULES csrbf_format csrbf_entropy csrbf_geom csrbf_entropy_encode csrbf_geom_encode)
# Coefficient coders (spec §10).
csrbf_add_test_suite(coef_tests DIR coef
  MODULES csrbf_format csrbf_entropy csrbf_coef csrbf_format_encode csrbf_entropy_encode
          csrbf_coef_encode
  LINK PkgConfig::ZSTD)
# PLY, normals, kernels, evaluator, PSNR, solver.
csrbf_add_test_suite(fit_core_tests DIR fit_core
  MODULES csrbf_format csrbf_implicit csrbf_fit_io csrbf_ply csrbf_ply_read csrbf_neighbours csrbf_fit_solve
  LINK Eigen3::Eigen nanoflann::nanoflann)
# MPU curvature, support size, subsampler.
csrbf_add_test_suite(fit_curvature_tests DIR fit_curvature
  MODULES csrbf_format csrbf_implicit csrbf_fit_io csrbf_ply csrbf_ply_read csrbf_neighbours csrbf_fit_curvature
          csrbf_fit_subsample
  LINK Eigen3::Eigen nanoflann::nanoflann)

# The installed package works for a user: find_package and pkg-config.
add_test(NAME install_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_package PROPERTIES TIMEOUT 600)

# The conformance vectors, decoded with the decoder-side modules only (this is
# also the check that decoding links without the encoder, Eigen or nanoflann).
csrbf_add_test_suite(conformance_tests DIR conformance
  MODULES csrbf_format csrbf_entropy csrbf_geom csrbf_coef csrbf_implicit csrbf_decode
  LINK PkgConfig::ZSTD)

# The frozen format's vectors are the ones spec/vectors/SHA256SUMS lists
# (spec §2.3): a regenerated or unlisted vector fails here.
add_test(NAME frozen_vectors COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-frozen-vectors.sh)

# The decoder's memory and work bounds (spec §11.3), measured with a counting
# operator new and work counters: decoder-side modules (mesh included), plus
# the coders' encoding halves that forge the inputs.
csrbf_add_test_suite(resource_tests DIR resources
  MODULES csrbf_format csrbf_entropy csrbf_geom csrbf_coef csrbf_implicit csrbf_decode csrbf_mesh
          csrbf_format_encode csrbf_entropy_encode csrbf_geom_encode csrbf_coef_encode
  LINK PkgConfig::ZSTD)

# End to end through the whole library (and the tools' input helpers).
if(TARGET csrbf_tool_common)
  csrbf_add_test_suite(pipeline_tests DIR pipeline MODULES csrbf_tool_common)
  # Allocation failures injected through the counting operator new: every
  # public entry point reports kOutOfMemory instead of throwing.
  csrbf_add_test_suite(oom_tests DIR oom MODULES csrbf_tool_common)
  if(TARGET oom_tests)
    target_sources(oom_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/resources/allocation_meter.cc)
  endif()
endif()

# The tools, run as a user runs them.
if(TARGET csrbf-enc)
  csrbf_add_test_suite(tools_tests DIR tools MODULES csrbf_tool_common)
  target_compile_definitions(tools_tests PRIVATE
    CSRBF_ENC="$<TARGET_FILE:csrbf-enc>" CSRBF_DEC="$<TARGET_FILE:csrbf-dec>"
    CSRBF_INFO="$<TARGET_FILE:csrbf-info>")
  add_dependencies(tools_tests csrbf-enc csrbf-dec csrbf-info)
endif()

# Mesh extraction, mesh writers, the renderer, and csrbf-dec --mesh/--render.
if(TARGET csrbf-dec)
  csrbf_add_test_suite(mesh_tests DIR mesh
    MODULES csrbf_format csrbf_implicit csrbf_mesh csrbf_tool_common)
  if(TARGET mesh_tests)
    target_compile_definitions(mesh_tests PRIVATE
      CSRBF_ENC="$<TARGET_FILE:csrbf-enc>" CSRBF_DEC="$<TARGET_FILE:csrbf-dec>")
    add_dependencies(mesh_tests csrbf-enc csrbf-dec)
  endif()
endif()

# csrbf-bench: its CSV and SVG writers, and the --quick run end to end.
if(TARGET csrbf-bench)
  csrbf_add_test_suite(bench_tests DIR bench MODULES csrbf_bench_tool csrbf_tool_common)
  if(TARGET bench_tests)
    target_compile_definitions(bench_tests PRIVATE CSRBF_BENCH="$<TARGET_FILE:csrbf-bench>")
    add_dependencies(bench_tests csrbf-bench)
  endif()
endif()

# The exact error metric (fit/metric): analytic shapes, brute-force
# references, and end to end on the shared models.
if(TARGET csrbf_tool_common)
  csrbf_add_test_suite(metric_tests DIR metric
    MODULES csrbf_format csrbf_implicit csrbf_mesh csrbf_metric csrbf_tool_common)
endif()

# The C API from C programs (C99, compiled as C, -pedantic-errors so that
# csrbf.h is strict C99): decoding against the decoder-only library, encoding
# against the shared library, and the thread-safety promises.
file(GLOB csrbf_valid_vectors CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/spec/vectors/valid/*.csrbf)
file(GLOB csrbf_invalid_vectors CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/spec/vectors/invalid/*.csrbf)
function(csrbf_add_c_test name src library)
  add_executable(${name} capi/${src} capi/test_util.c)
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINKER_LANGUAGE CXX)  # the static libraries are C++
  target_compile_options(${name} PRIVATE -pedantic-errors)
  target_link_libraries(${name} PRIVATE ${library} m)
endfunction()
csrbf_add_c_test(capi_decode_test decode_test.c csrbfcodec_dec)
add_test(NAME capi_decode COMMAND capi_decode_test
  --valid ${csrbf_valid_vectors} --invalid ${csrbf_invalid_vectors})
find_package(Threads REQUIRED)
csrbf_add_c_test(capi_threads_test threads_test.c csrbfcodec_dec)
target_link_libraries(capi_threads_test PRIVATE Threads::Threads)
add_test(NAME capi_threads
  COMMAND capi_threads_test ${PROJECT_SOURCE_DIR}/spec/vectors/valid/003-sphere-300.csrbf)
csrbf_add_c_test(capi_encode_test encode_test.c csrbfcodec_shared)
add_test(NAME capi_encode COMMAND capi_encode_test)
set_tests_properties(capi_decode capi_threads capi_encode PROPERTIES TIMEOUT 600)

# The floating-point guard trips on fast-math, x87 precision and FMA
# contraction (format/fp_guard/, DEVELOPERS.md "Floating-point guard").
add_test(NAME fp_guard COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fp_guard/check.sh
  ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(fp_guard PROPERTIES TIMEOUT 600)
