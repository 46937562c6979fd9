# Command-line tools and benchmarks.

# Shared by the tools: argument parsing, atomic file output, PLY input and the
# built-in shapes, reports. The decoding half (csrbf_tool_common_dec: CLI
# I/O, output files and precision, the renderer, work limits, the exact-error
# report, input point sets without normal estimation, the built-in shapes,
# the csrbf-info fields) links libcsrbfcodec_dec alone, so that csrbf-dec
# and csrbf-info link no encoder; the rest (csrbf_tool_common: the encode
# report, LoadPointCloud with normal estimation) needs the encoder.
set(tool_encode_srcs)
foreach(f encode_report ply_input_estimated)
  list(APPEND tool_encode_srcs ${CMAKE_CURRENT_SOURCE_DIR}/common/${f}.cc)
endforeach()
file(GLOB tool_decode_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cc)
list(REMOVE_ITEM tool_decode_srcs ${tool_encode_srcs})
# libpng: the software renderer (common/render.cc) writes PNG.
find_package(PNG REQUIRED)
add_library(csrbf_tool_common_dec STATIC ${tool_decode_srcs})
# tools/common/*.h at their root-relative paths (tools/common/args.h).
file(GLOB tool_common_headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.h)
add_library(csrbf_tool_common_headers INTERFACE)
csrbf_header_tree(csrbf_tool_common_headers ${tool_common_headers})
# The library's public headers, and of its internal ones only
# format/api_guard.h (csrbf_format_headers): the renderer and EncodePng map
# exceptions to Status as the library does.
target_link_libraries(csrbf_tool_common_dec PUBLIC csrbfcodec_dec csrbf_tool_common_headers
  PRIVATE csrbf_format_headers PNG::PNG)
add_library(csrbf_tool_common STATIC ${tool_encode_srcs})
target_link_libraries(csrbf_tool_common PUBLIC csrbf_tool_common_dec csrbfcodec)

# csrbf-dec and csrbf-info decode with the decoder-only library
# (scripts/check-dec-symbols.sh checks their link line and symbols);
# csrbf-enc links the whole library.
add_executable(csrbf-dec csrbf_dec.cc)
target_link_libraries(csrbf-dec PRIVATE csrbf_tool_common_dec)
add_executable(csrbf-info csrbf_info.cc)
target_link_libraries(csrbf-info PRIVATE csrbf_tool_common_dec)
add_executable(csrbf-enc csrbf_enc.cc)
target_link_libraries(csrbf-enc PRIVATE csrbf_tool_common)
install(TARGETS csrbf-enc csrbf-dec csrbf-info RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The benchmarks' headers (tools/bench/*.h) at their root-relative paths; the
# benchmarks also reach into the library's internals (csrbfcodec_internal:
# the staged encoder, the solver's assembly, ...).
file(GLOB bench_headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.h)
add_library(csrbf_bench_headers INTERFACE)
csrbf_header_tree(csrbf_bench_headers ${bench_headers})
target_link_libraries(csrbf_bench_headers INTERFACE csrbfcodec_internal)

# Google Benchmark throughput benchmarks: every tools/bench/*_bench.cc is one
# executable linked against the whole library and the tools' common code (the
# generated shapes), and Draco where the benchmark compares against it.
if(CSRBF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  find_package(draco QUIET)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  if(benchmark_FOUND)
    foreach(src IN LISTS bench_srcs)
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE csrbfcodec csrbf_tool_common csrbf_bench_headers
        benchmark::benchmark)
      target_compile_definitions(${name} PRIVATE
        CSRBF_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
      if(draco_FOUND)
        target_link_libraries(${name} PRIVATE draco::draco)
        target_compile_definitions(${name} PRIVATE CSRBF_HAVE_DRACO=1)
      endif()
    endforeach()
  endif()
endif()

# Writes spec/vectors (run deliberately; see spec/vectors/README.md).
add_executable(csrbf-make-vectors make_vectors.cc)
target_link_libraries(csrbf-make-vectors PRIVATE csrbf_tool_common)

# csrbf-bench: the paper's figures against the baselines, written to
# BENCHMARKS.md. Its sources are tools/bench/*.cc except the Google Benchmark
# *_bench.cc files above. The VTK mesh decimations (paper Figure 4) are built
# only when VTK is found; without it the report says they are missing. Built
# with the benchmarks: the sanitizer stage of scripts/test.sh leaves out both.
if(CSRBF_BUILD_BENCHMARKS)
  file(GLOB bench_tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  list(FILTER bench_tool_srcs EXCLUDE REGEX "_bench\\.cc$")
  add_library(csrbf_bench_tool STATIC ${bench_tool_srcs})
  target_link_libraries(csrbf_bench_tool PUBLIC csrbf_tool_common csrbf_bench_headers)
  find_package(VTK COMPONENTS FiltersCore FiltersHybrid CommonCore CommonDataModel QUIET)
  if(VTK_FOUND)
    target_link_libraries(csrbf_bench_tool PRIVATE ${VTK_LIBRARIES})
    target_compile_definitions(csrbf_bench_tool PRIVATE CSRBF_HAVE_VTK=1)
    vtk_module_autoinit(TARGETS csrbf_bench_tool MODULES ${VTK_LIBRARIES})
  else()
    message(STATUS "csrbf-bench: VTK not found; Figure 4 will lack the mesh decimations")
  endif()
  add_executable(csrbf-bench csrbf_bench.cc)
  target_link_libraries(csrbf-bench PRIVATE csrbf_bench_tool)
  install(TARGETS csrbf-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
