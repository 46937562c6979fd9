# The WebAssembly decoder and the viewer page (README "In the browser").
#
# Under emcmake with -DCSRBF_WASM=ON: csrbf.js + csrbf.wasm (the decoder-side
# modules, wasm/exports.cc and the JavaScript API wasm/api.js) and the page
# from web/, all in <build>/web/. Natively: csrbf-wasm-bench-native, which
# times the module's C++ side (decoder_session.cc) for web/bench.js.

# wasm/*.h at their root-relative paths, and the csrbf-info field names of
# tools/common (header only) that the module's info() shares.
add_library(csrbf_wasm_headers INTERFACE)
csrbf_header_tree(csrbf_wasm_headers wasm/decoder_session.h tools/common/json_writer.h
  tools/common/report_fields.h)

if(NOT CSRBF_WASM)
  if(CSRBF_BUILD_TOOLS)
    add_executable(csrbf-wasm-bench-native bench_native.cc decoder_session.cc)
    target_link_libraries(csrbf-wasm-bench-native PRIVATE csrbfcodec_dec csrbf_wasm_headers)
  endif()
  return()
endif()

set(web_out ${PROJECT_BINARY_DIR}/web)

# fzstd (CommonJS) wrapped so that it defines one name, csrbfFzstd, inside the
# module's factory, where wasm/zstd/zstd_api.cc calls it.
file(READ "${CSRBF_FZSTD_JS}" fzstd_source)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fzstd_pre.js
     "// fzstd from npm (MIT), web/node_modules/fzstd/lib/index.js\n"
     "var csrbfFzstd = (function () {\nvar module = { exports: {} }, exports = module.exports;\n"
     "${fzstd_source}\nreturn module.exports;\n})();\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CSRBF_FZSTD_JS}")

add_library(csrbf_wasm_dec STATIC ${dec_objects})
add_executable(csrbf_wasm exports.cc decoder_session.cc)
target_include_directories(csrbf_wasm PRIVATE ${CSRBF_PUBLIC_INCLUDE_DIRS})
target_link_libraries(csrbf_wasm PRIVATE csrbf_wasm_dec csrbf_wasm_zstd csrbf_wasm_headers)
set_target_properties(csrbf_wasm PROPERTIES OUTPUT_NAME csrbf SUFFIX .js
                      RUNTIME_OUTPUT_DIRECTORY ${web_out})
target_link_options(csrbf_wasm PRIVATE
  -sMODULARIZE=1 -sEXPORT_NAME=createCsrbfModule
  -sENVIRONMENT=web,worker,node
  # A decoded model grows with the file; 2 GiB is the most a 32-bit heap
  # gives, and the API's default limits stay well below it (decoder_session.h).
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB
  -sFILESYSTEM=0 -sDYNAMIC_EXECUTION=0
  -sEXPORTED_FUNCTIONS=_malloc,_free
  --pre-js ${CMAKE_CURRENT_BINARY_DIR}/fzstd_pre.js
  --extern-post-js ${CMAKE_CURRENT_SOURCE_DIR}/api.js)
set_property(TARGET csrbf_wasm APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/api.js ${CMAKE_CURRENT_BINARY_DIR}/fzstd_pre.js)

# The page: copied beside the module, so <build>/web is the whole site.
set(page_files index.html viewer.js worker.js)
set(page_outputs "")
foreach(f IN LISTS page_files)
  add_custom_command(OUTPUT ${web_out}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/web/${f} ${web_out}/${f}
    DEPENDS ${PROJECT_SOURCE_DIR}/web/${f})
  list(APPEND page_outputs ${web_out}/${f})
endforeach()
add_custom_target(csrbf_web_page ALL DEPENDS ${page_outputs})
