# A program built against the INSTALLED package, as a user would build it.
cmake_minimum_required(VERSION 3.25)
project(csrbf_install_consumer LANGUAGES CXX)
find_package(csrbfcodec REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE csrbfcodec::csrbfcodec)

# The example program of tools/examples, built against the installed package.
add_executable(evaluate_decoded ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/examples/evaluate_decoded.cc)
target_link_libraries(evaluate_decoded PRIVATE csrbfcodec::csrbfcodec)
