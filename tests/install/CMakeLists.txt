# A program built against the INSTALLED package, as a user would build it.
cmake_minimum_required(VERSION 3.25)
project(csrbf_install_consumer LANGUAGES C CXX)
find_package(csrbfcodec REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE csrbfcodec::csrbfcodec)

# The example program of tools/examples, built against the installed package.
add_executable(evaluate_decoded ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/examples/evaluate_decoded.cc)
target_link_libraries(evaluate_decoded PRIVATE csrbfcodec::csrbfcodec)

# The C API (csrbf.h) from a C99 program: against the shared library, the
# static one (C++ inside: CMake links it with the C++ runtime since this
# project enables CXX), and, decoding only, the decoder-only library.
add_executable(c_consumer c_consumer.c)
target_link_libraries(c_consumer PRIVATE csrbfcodec::csrbfcodec_shared m)
add_executable(c_consumer_static c_consumer.c)
target_link_libraries(c_consumer_static PRIVATE csrbfcodec::csrbfcodec m)
add_executable(c_decode_consumer c_consumer.c)
target_compile_definitions(c_decode_consumer PRIVATE CSRBF_DECODE_ONLY)
target_link_libraries(c_decode_consumer PRIVATE csrbfcodec::csrbfcodec_dec m)
set_target_properties(c_consumer c_consumer_static c_decode_consumer PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
