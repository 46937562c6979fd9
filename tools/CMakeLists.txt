# Command-line tools and benchmarks.

# Shared by the tools: argument parsing, atomic file output, PLY input and the
# built-in shapes, reports. The decoding half (csrbf_tool_common_dec: CLI
# I/O, output files and precision, the renderer, work limits, the exact-error
# report) names no library, so that csrbf-dec links it with
# libcsrbfcodec_dec alone; the rest (csrbf_tool_common) needs the encoder.
file(GLOB tool_common_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cc)
set(tool_decode_srcs)
foreach(f cli_io exact_report output_files output_precision render work_limits)
  list(APPEND tool_decode_srcs ${CMAKE_CURRENT_SOURCE_DIR}/common/${f}.cc)
endforeach()
list(REMOVE_ITEM tool_common_srcs ${tool_decode_srcs})
# libpng: the software renderer (common/render.cc) writes PNG.
find_package(PNG REQUIRED)
add_library(csrbf_tool_common_dec STATIC ${tool_decode_srcs})
target_include_directories(csrbf_tool_common_dec PUBLIC ${PROJECT_SOURCE_DIR} ${CSRBF_PUBLIC_INCLUDE_DIRS})
target_link_libraries(csrbf_tool_common_dec PRIVATE PNG::PNG)
add_library(csrbf_tool_common STATIC ${tool_common_srcs})
target_link_libraries(csrbf_tool_common PUBLIC csrbf_tool_common_dec csrbfcodec
  PRIVATE Eigen3::Eigen nanoflann::nanoflann)

# csrbf-dec decodes with the decoder-only library, plus the PLY reader of
# fit/io for the query points of --eval (the reader's normal estimation comes
# with it; it is not called, compute_normals = false). csrbf-enc and
# csrbf-info (whose --original comparison reads and estimates normals with
# fit/io, and whose support figure uses fit/subsample) link the whole library.
add_executable(csrbf-dec csrbf_dec.cc)
target_link_libraries(csrbf-dec PRIVATE csrbf_tool_common_dec csrbf_fit_io csrbfcodec_dec)
foreach(tool enc info)
  add_executable(csrbf-${tool} csrbf_${tool}.cc)
  target_link_libraries(csrbf-${tool} PRIVATE csrbf_tool_common)
endforeach()
install(TARGETS csrbf-enc csrbf-dec csrbf-info RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# csrbf-info matches original points to decoded ones (kd-tree, header only).
target_link_libraries(csrbf-info PRIVATE nanoflann::nanoflann)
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
      target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
      target_link_libraries(${name} PRIVATE csrbfcodec csrbf_tool_common benchmark::benchmark
        Eigen3::Eigen nanoflann::nanoflann)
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
# only when VTK is found; without it the report says they are missing.
file(GLOB bench_tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
list(FILTER bench_tool_srcs EXCLUDE REGEX "_bench\\.cc$")
add_library(csrbf_bench_tool STATIC ${bench_tool_srcs})
target_link_libraries(csrbf_bench_tool PUBLIC csrbf_tool_common PRIVATE Eigen3::Eigen nanoflann::nanoflann)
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
