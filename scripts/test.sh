#!/usr/bin/env bash
# Fresh Debian 12 -> every test. .ci/run runs exactly this.
#
#  1. Format check of the folders in the house format (scripts/check-format.sh).
#  2. Release build (gcc, -Werror), the check that the decoder-only library
#     and the decoding tools (csrbf-dec, csrbf-info) hold no encoder code
#     (scripts/check-dec-symbols.sh), and the whole
#     CTest suite: unit tests,
#     conformance vectors, end-to-end and CLI tests, the C API from C, the
#     floating-point guard, the install check, the replay of every fuzz
#     regression and corpus file, and the Python module's pytest suite; then
#     the module installed with pip into .venv (scripts/install-python.sh) and
#     checked there.
#  3. The WebAssembly decoder and the viewer page (scripts/test-web.sh):
#     against the native tools of stage 2 under Node, and in headless
#     Chromium when Chromium is installed (the test says when it skips).
#  4. clang-tidy on the C API and format/ (scripts/check-tidy.sh).
#  5. The decoder-only library and its conformance tests built as 32-bit x86
#     (scripts/i386-toolchain.cmake) and run.
#  6. Sanitizer build (clang-14, ASan + UBSan, libFuzzer instrumentation) and
#     the tests again under it, but for the model-scale encodes listed in
#     scripts/sanitizer-excluded-tests.txt and the benchmark tools (csrbf-bench
#     and its tests ran in stage 2).
#  7. Each libFuzzer target for a bounded time (FUZZ_SECONDS, default 20),
#     one per core side by side.
#
# CSRBF_QUICK=1 runs only stages 1 to 3 (for a fast local check).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
stage() { printf '\n== %s (%s)\n' "$1" "$(date +%T)"; }

stage "format check"
bash scripts/check-format.sh

stage "release build"
build=${CSRBF_BUILD_DIR:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSRBF_WERROR=ON -DCSRBF_PYTHON=ON >/dev/null
cmake --build "$build" -j"$(nproc)"
bash scripts/check-dec-symbols.sh "$build"
stage "release tests"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 900
stage "python module installed with pip"
bash scripts/install-python.sh "$build"
CSRBF_TEST_INSTALLED=1 PYTHONDONTWRITEBYTECODE=1 "${CSRBF_VENV:-.venv}/bin/python" -m pytest -q \
  -p no:cacheprovider python/tests/test_installed.py python/tests/test_example.py

stage "WebAssembly decoder and viewer page"
CSRBF_BUILD_DIR="$build" bash scripts/test-web.sh

if [ "${CSRBF_QUICK:-0}" = 1 ]; then exit 0; fi

stage "static checks (clang-tidy-14)"
bash scripts/check-tidy.sh "${CSRBF_TIDY_BUILD_DIR:-build/tidy}"

stage "32-bit decoder build (gcc -m32, SSE2)"
b32=${CSRBF_I386_BUILD_DIR:-build/i386}
cmake -S . -B "$b32" --toolchain scripts/i386-toolchain.cmake -DCMAKE_BUILD_TYPE=Release \
  -DCSRBF_WERROR=ON -DCSRBF_BUILD_TOOLS=OFF -DCSRBF_BUILD_BENCHMARKS=OFF >/dev/null
# Only the library and two small tests: the stage costs ~100 CPU-s, nearly all
# of it compiling the library (DEVELOPERS.md, "32-bit decoder").
cmake --build "$b32" -j"$(nproc)" --target csrbfcodec_dec conformance_tests capi_threads_test
stage "32-bit decoder tests"
"$b32/tests/conformance_tests" --gtest_brief=1
ctest --test-dir "$b32" --output-on-failure -R '^capi_threads$'

stage "sanitizer build (clang-14, ASan + UBSan)"
sbuild=${CSRBF_SANITIZE_BUILD_DIR:-build/sanitize}
CC=clang-14 CXX=clang++-14 cmake -S . -B "$sbuild" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCSRBF_WERROR=ON -DCSRBF_BUILD_FUZZERS=ON -DCSRBF_BUILD_TOOLS=ON -DCSRBF_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$sbuild" -j"$(nproc)"
stage "tests under ASan + UBSan"
# Leaks are errors too. The model-scale encodes listed in
# scripts/sanitizer-excluded-tests.txt ran in the release stage; their code
# runs here through the smaller tests.
excluded=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' scripts/sanitizer-excluded-tests.txt | paste -sd'|')
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$sbuild" --output-on-failure -j"$(nproc)" --timeout 1800 \
  -E "^(${excluded})\$"

stage "fuzzing, ${FUZZ_SECONDS:-20} s per target"
CSRBF_FUZZ_BUILD_DIR="$sbuild" SECONDS_PER_TARGET="${FUZZ_SECONDS:-20}" bash scripts/fuzz.sh
stage "all tests passed"
