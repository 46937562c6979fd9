#!/usr/bin/env bash
# clang-tidy-14 (.clang-tidy) on the sources of the listed folders and on the
# headers under them. Each source costs 2 to 7 CPU-seconds (parsing, not the
# checks), so CI checks a short list: the C API, whose functions must let no
# exception escape, and format/, the first parser of a file's bytes (14
# sources, 60 to 75 CPU-s). --all adds the rest of the decoder side (45
# sources, about 200 CPU-s, 1.5 to 2 minutes on 2 cores); the encoder and the
# tools are not clean yet. DEVELOPERS.md, "Formatting and static checks".
#   bash scripts/check-tidy.sh [--all] [BUILD_DIR]
# BUILD_DIR (default build/tidy) is configured here, with clang-14 and
# CMAKE_EXPORT_COMPILE_COMMANDS, when it has no compile_commands.json; nothing
# is built.
set -euo pipefail
cd "$(dirname "$0")/.."
folders=(capi format)
if [ "${1:-}" = --all ]; then
  shift
  # The rest of the decoder side (the code that reads hostile bytes).
  folders+=(codec/coef codec/decode codec/entropy codec/geom fit/implicit fit/mesh)
fi
build=${1:-build/tidy}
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
