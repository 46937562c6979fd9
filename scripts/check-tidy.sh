#!/usr/bin/env bash
# clang-tidy-14 (.clang-tidy) on the sources of the listed folders and on the
# headers under them. Scoped to folders because a whole-tree run takes ~15
# CPU-minutes, more than CI can spend, and because the encoder and tools are
# being rewritten; a folder joins once it passes.
# DEVELOPERS.md, "Formatting and static checks".
#   bash scripts/check-tidy.sh [BUILD_DIR]
# BUILD_DIR (default build/tidy) is configured here, with clang-14 and
# CMAKE_EXPORT_COMPILE_COMMANDS, when it has no compile_commands.json; nothing
# is built.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/tidy}
# The decoder side and the C API (the code that reads hostile bytes).
folders=(
  capi
  codec/coef
  codec/decode
  codec/entropy
  codec/geom
  fit/implicit
  fit/mesh
  format
)
if [ ! -f "$build/compile_commands.json" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCSRBF_BUILD_BENCHMARKS=OFF >/dev/null
fi
root=$(pwd)
regex=$(printf '%s|' "${folders[@]}")
regex="^$root/(${regex%|})/"
count=$(python3 -c 'import json, re, sys
print(len({e["file"] for e in json.load(open(sys.argv[1])) if re.match(sys.argv[2], e["file"])}))' \
  "$build/compile_commands.json" "$regex")
# The last argument selects the compile_commands.json entries to check (a regex).
if ! run-clang-tidy-14 -quiet -p "$build" -j "$(nproc)" -header-filter="$regex" "$regex" \
  >"$build/clang-tidy.log" 2>&1; then
  sed 's/\x1b\[[0-9;]*m//g' "$build/clang-tidy.log" | grep -E "(warning|error):" | sort -u
  echo "check-tidy: findings above (whole log: $build/clang-tidy.log)"
  exit 1
fi
echo "check-tidy: $count sources in ${#folders[@]} folders pass .clang-tidy"
