#!/usr/bin/env bash
# The browser part's tests: builds it (build-web.sh), then runs, under Node's
# test runner, the WebAssembly decoder against the native one
# (web/test/decoder.test.js) and the viewer in headless Chromium
# (web/test/browser.test.js, which says so and skips when Chromium is not
# installed). Needs the native release build's tools: CSRBF_BUILD_DIR
# (default build/release, as scripts/test.sh builds them).
set -euo pipefail
cd "$(dirname "$0")/.."
native=${CSRBF_BUILD_DIR:-build/release}
build=${CSRBF_WASM_BUILD_DIR:-build/wasm}
bash scripts/build-web.sh

export CSRBF_WEB_DIR="$PWD/$build/web"
export CSRBF_NATIVE_TOOLS="$PWD/$native/tools"
export CSRBF_SHARED_DATA_DIR=${CSRBF_SHARED_DATA_DIR:-$PWD/../shared/data}
export CSRBF_TEST_ARTIFACTS=${CSRBF_TEST_ARTIFACTS:-$PWD/$build/test-artifacts}
node --test web/test/decoder.test.js web/test/browser.test.js
echo "test-web: screenshots in $CSRBF_TEST_ARTIFACTS"
