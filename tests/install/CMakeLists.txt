# A program built against the INSTALLED package, as a user would build it.
cmake_minimum_required(VERSION 3.25)
project(csrbf_install_consumer LANGUAGES CXX)
find_package(csrbfcodec REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE csrbfcodec::csrbfcodec)
