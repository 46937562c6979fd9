find_package(GTest REQUIRED)
include(GoogleTest)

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
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_MODULES} ${T_LINK} GTest::gtest_main GTest::gmock)
  # Tests find ../shared/data and spec/vectors through these.
  target_compile_definitions(${name} PRIVATE
    CSRBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CSRBF_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

csrbf_add_test_suite(format_tests DIR format MODULES csrbf_format)
csrbf_add_test_suite(codec_tests DIR codec
  MODULES csrbf_format csrbf_entropy csrbf_geom csrbf_coef LINK PkgConfig::ZSTD)
csrbf_add_test_suite(fit_tests DIR fit
  MODULES csrbf_format csrbf_implicit csrbf_fit_io csrbf_fit_curvature csrbf_fit_solve
  LINK Eigen3::Eigen nanoflann::nanoflann)
