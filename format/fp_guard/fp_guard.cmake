# The floating-point guard (fp_guard.h, fp_probe.cc; DEVELOPERS.md,
# "Floating-point guard"). Included by the top-level CMakeLists.txt and by the
# guard's own test (tests/fp_guard/).
#
#   csrbf_add_fp_check()       target csrbf_fp_check: builds fp_probe.cc with
#                              the flags of the calling directory and runs it;
#                              the build fails when a rule of spec §1.2 fails.
#   csrbf_fp_guard(<target>)   force-includes fp_guard.h into every source of
#                              <target> and makes it compile after the check.
set(CSRBF_FP_GUARD_DIR ${CMAKE_CURRENT_LIST_DIR})
cmake_path(GET CSRBF_FP_GUARD_DIR PARENT_PATH csrbf_fp_guard_format_dir)
cmake_path(GET csrbf_fp_guard_format_dir PARENT_PATH CSRBF_FP_GUARD_ROOT)

function(csrbf_add_fp_check)
  add_executable(csrbf_fp_probe ${CSRBF_FP_GUARD_DIR}/fp_probe.cc)
  target_include_directories(csrbf_fp_probe PRIVATE ${CSRBF_FP_GUARD_ROOT})
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/csrbf_fp_probe.passed)
  if(CMAKE_CROSSCOMPILING)
    # The build machine's results say nothing about the target's, and an
    # emulator may not run (emcmake's node options, for one): build the probe
    # so that it compiles, and leave the checks to fp_guard.h.
    message(STATUS "csrbf: cross-compiling: the floating-point probe is built, not run")
    add_custom_command(OUTPUT ${stamp} COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
                       DEPENDS csrbf_fp_probe)
  else()
    add_custom_command(OUTPUT ${stamp}
      COMMAND $<TARGET_FILE:csrbf_fp_probe>
      COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
      DEPENDS csrbf_fp_probe
      COMMENT "Checking that the compiler flags keep binary64 arithmetic exact (spec §1.2)")
  endif()
  add_custom_target(csrbf_fp_check ALL DEPENDS ${stamp})
endfunction()

function(csrbf_fp_guard target)
  target_compile_options(${target} PRIVATE "SHELL:-include ${CSRBF_FP_GUARD_DIR}/fp_guard.h")
  add_dependencies(${target} csrbf_fp_check)
endfunction()
