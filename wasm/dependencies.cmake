# The libraries the decoder modules link, for the WebAssembly build
# (CSRBF_WASM, included by the top-level CMakeLists.txt before the modules).
#
# zstd: csrbf_coef links PkgConfig::ZSTD. Debian's libzstd is native only and
# no Debian binary package ships the zstd C sources (librust-zstd-sys-dev and
# the Go wrappers have them stripped), and Emscripten 3.1.6 has no zstd port.
# So here PkgConfig::ZSTD is wasm/zstd: libzstd's decoding API (zstd.h) over
# the npm package fzstd, a pure-JavaScript zstd decompressor, pinned in
# web/package-lock.json. The frame checks libzstd makes and fzstd does not
# (content size, checksum) are in wasm/zstd/zstd_frame.cc.
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "CSRBF_WASM needs the Emscripten toolchain: "
                      "emcmake cmake -S . -B build/wasm -DCSRBF_WASM=ON (scripts/build-web.sh)")
endif()

# Every file of this build sees wasm/compat/cxx20.h (what Emscripten 3.1.6's
# libc++ lacks of C++20).
add_compile_options("SHELL:-include ${PROJECT_SOURCE_DIR}/wasm/compat/cxx20.h")

set(CSRBF_FZSTD_JS "${PROJECT_SOURCE_DIR}/web/node_modules/fzstd/lib/index.js" CACHE FILEPATH
    "fzstd's CommonJS build, from npm ci in web/")
if(NOT EXISTS "${CSRBF_FZSTD_JS}")
  message(FATAL_ERROR "${CSRBF_FZSTD_JS} not found: run `npm ci --prefix web` "
                      "(scripts/build-web.sh does)")
endif()

add_library(csrbf_wasm_zstd STATIC ${PROJECT_SOURCE_DIR}/wasm/zstd/zstd_api.cc
                                   ${PROJECT_SOURCE_DIR}/wasm/zstd/zstd_frame.cc)
target_include_directories(csrbf_wasm_zstd PUBLIC ${PROJECT_SOURCE_DIR}/wasm/zstd
                           PRIVATE ${PROJECT_SOURCE_DIR})
add_library(PkgConfig::ZSTD INTERFACE IMPORTED GLOBAL)
target_link_libraries(PkgConfig::ZSTD INTERFACE csrbf_wasm_zstd)
