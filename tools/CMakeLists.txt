# Command-line tools and benchmarks.

# Google Benchmark throughput benchmarks: every tools/bench/*_bench.cc is one
# executable linked against the whole library (and Draco where the benchmark
# compares against it).
if(CSRBF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  find_package(draco QUIET)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  if(benchmark_FOUND)
    foreach(src IN LISTS bench_srcs)
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
      target_link_libraries(${name} PRIVATE csrbfcodec benchmark::benchmark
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
