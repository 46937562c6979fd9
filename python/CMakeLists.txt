# The Python extension module csrbf._csrbf (pybind11) and, in the build tree,
# an importable package: build/<dir>/python/csrbf/ holds the module next to
# links to python/csrbf/*.py and the type stubs, so tests run without
# installing. `pip install --no-build-isolation .` (setup.py) drives this
# same target.
if(NOT TARGET csrbf_tool_common)
  message(FATAL_ERROR "CSRBF_PYTHON needs CSRBF_BUILD_TOOLS=ON: the binding shares the "
                      "renderer and the csrbf-info fields of tools/common")
endif()

# Debian's interpreter (python3-numpy and python3-pytest are packaged for
# it) unless the caller names one; pip passes the interpreter it runs under.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

file(GLOB csrbf_python_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(csrbf_python MODULE ${csrbf_python_srcs})
set(CSRBF_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/csrbf)
set_target_properties(csrbf_python PROPERTIES OUTPUT_NAME _csrbf
  LIBRARY_OUTPUT_DIRECTORY ${CSRBF_PYTHON_PACKAGE_DIR})
# python/src/*.h at their root-relative paths; the library's public headers
# and tools/common come with csrbf_tool_common.
file(GLOB csrbf_python_headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h)
add_library(csrbf_python_headers INTERFACE)
csrbf_header_tree(csrbf_python_headers ${csrbf_python_headers})
target_link_libraries(csrbf_python PRIVATE csrbf_tool_common csrbf_python_headers)
# The library's symbols stay local to the module, so calls between them are
# direct, as in an executable that links the library, rather than through the
# PLT (objdump found hot calls such as Implicit::AxisRange and
# RangeEncoder::ShiftLow going through it); the module exports PyInit__csrbf
# and no library symbol.
target_link_options(csrbf_python PRIVATE -Wl,--exclude-libs,ALL)

file(MAKE_DIRECTORY ${CSRBF_PYTHON_PACKAGE_DIR})
file(GLOB csrbf_python_package_files CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/csrbf/*.py ${CMAKE_CURRENT_SOURCE_DIR}/csrbf/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/csrbf/py.typed)
foreach(f IN LISTS csrbf_python_package_files)
  get_filename_component(name ${f} NAME)
  file(CREATE_LINK ${f} ${CSRBF_PYTHON_PACKAGE_DIR}/${name} SYMBOLIC)
endforeach()

if(CSRBF_BUILD_TESTS)
  # The pytest suite against the build-tree package, with the CLIs it
  # compares against.
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 1800
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;CSRBF_ENC=$<TARGET_FILE:csrbf-enc>;CSRBF_DEC=$<TARGET_FILE:csrbf-dec>;CSRBF_INFO=$<TARGET_FILE:csrbf-info>;CSRBF_SHARED_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data;CSRBF_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The C++ side of the binding's overhead benchmark (python/bench/overhead.py).
add_executable(csrbf_python_overhead_ref bench/overhead_ref.cc)
target_link_libraries(csrbf_python_overhead_ref PRIVATE csrbfcodec)
