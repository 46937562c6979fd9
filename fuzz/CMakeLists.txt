# Fuzz targets (issue "robustness", spec §11.3). Each fuzz_<name>.cc defines
# LLVMFuzzerTestOneInput and is built two ways:
#  - always (with the tests): <name>_regression, a plain main() that replays
#    fuzz/regressions/<name>/, fuzz/corpus/<name>/ and the spec vectors, so
#    every past crash stays fixed on every build;
#  - with -DCSRBF_BUILD_FUZZERS=ON and clang: <name>_fuzzer, a libFuzzer
#    binary with ASan and UBSan (scripts/fuzz.sh builds and runs them).
set(CSRBF_FUZZ_TARGETS container decode positions normals coefficients halvings ply)

# fuzz/*.h at their root-relative paths; the targets use the public API.
add_library(csrbf_fuzz_headers INTERFACE)
csrbf_header_tree(csrbf_fuzz_headers fuzz/fuzz_util.h)

foreach(t IN LISTS CSRBF_FUZZ_TARGETS)
  if(CSRBF_BUILD_TESTS)
    add_executable(${t}_regression fuzz_${t}.cc regression_main.cc)
    target_link_libraries(${t}_regression PRIVATE csrbfcodec csrbf_fuzz_headers)
    add_test(NAME fuzz_regression_${t}
      COMMAND ${t}_regression ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}
              ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${PROJECT_SOURCE_DIR}/spec/vectors)
    set_tests_properties(fuzz_regression_${t} PROPERTIES TIMEOUT 300)
  endif()
  if(CSRBF_BUILD_FUZZERS)
    add_executable(${t}_fuzzer fuzz_${t}.cc)
    target_link_libraries(${t}_fuzzer PRIVATE csrbfcodec csrbf_fuzz_headers)
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
