# A build that uses the floating-point guard exactly as the library's modules
# do (csrbf_add_fp_check, csrbf_fp_guard), on one real decoder source with
# spec arithmetic. tests/fp_guard/check.sh configures it with good and bad
# CMAKE_CXX_FLAGS.
cmake_minimum_required(VERSION 3.25)
project(csrbf_fp_guard_test LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(${CSRBF_SOURCE_DIR}/format/fp_guard/fp_guard.cmake)
csrbf_add_fp_check()
add_library(guarded OBJECT ${CSRBF_SOURCE_DIR}/fit/implicit/kernel.cc)
target_include_directories(guarded PRIVATE ${CSRBF_SOURCE_DIR}
  ${CSRBF_SOURCE_DIR}/format/include ${CSRBF_SOURCE_DIR}/fit/implicit/include)
csrbf_fp_guard(guarded)
