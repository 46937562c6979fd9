#!/usr/bin/env bash
# Builds the WebAssembly decoder (csrbf.js + csrbf.wasm) and the viewer page
# into build/wasm/web (CSRBF_WASM_BUILD_DIR overrides build/wasm), and prints
# the module's size. Needs Debian's emscripten and nodejs (install-deps.sh)
# and the npm registry for web/package-lock.json (fzstd; playwright-core for
# the browser test).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${CSRBF_WASM_BUILD_DIR:-build/wasm}
# Debian's emscripten loads acorn from /usr/share/nodejs, which Debian's own
# node searches by itself but another node build does not.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}

npm ci --prefix web --no-audit --no-fund --loglevel=error
emcmake cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSRBF_WASM=ON -DCSRBF_WERROR=ON >/dev/null
cmake --build "$build" -j"$(nproc)"

total=0
for f in csrbf.wasm csrbf.js; do
  raw=$(stat -c %s "$build/web/$f")
  gz=$(gzip -9c "$build/web/$f" | wc -c)
  total=$((total + gz))
  printf 'build-web: %-10s %8d bytes, %7d gzip -9\n' "$f" "$raw" "$gz"
done
printf 'build-web: decoder + mesher %d bytes gzip (goal < 300 KB)\n' "$total"
echo "build-web: the page is $build/web; open it with"
echo "    python3 -m http.server -d $build/web 8000    # then http://localhost:8000/"
