#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (ASan + UBSan) and runs each for
# SECONDS (default 60). New crashes are copied into fuzz/regressions/<target>/,
# where the normal test suite replays them on every build.
#
#   bash scripts/fuzz.sh                 # every target, 60 s each
#   SECONDS_PER_TARGET=3600 bash scripts/fuzz.sh decode   # one target, an hour
#   FUZZ_JOBS=1 bash scripts/fuzz.sh     # one target at a time
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${CSRBF_FUZZ_BUILD_DIR:-build/fuzz}
# A build tree given by CSRBF_FUZZ_BUILD_DIR (scripts/test.sh passes its
# sanitizer tree) is used as configured; otherwise a fuzz-only tree is made.
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCSRBF_BUILD_FUZZERS=ON -DCSRBF_BUILD_TESTS=OFF -DCSRBF_BUILD_TOOLS=OFF \
    -DCSRBF_BUILD_BENCHMARKS=OFF >/dev/null
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(container decode positions normals coefficients halvings ply)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/%/_fuzzer}" >/dev/null
seconds=${SECONDS_PER_TARGET:-60}
# One target runs on one core: up to FUZZ_JOBS (default nproc) run side by
# side, each into its own log, reported in the order given once all are done.
jobs=${FUZZ_JOBS:-$(nproc)}
run_target() {
  local t=$1 work="$build/corpus/$1"
  mkdir -p "$work" "fuzz/regressions/$t" "$build/artifacts/$t"
  local seeds=("fuzz/corpus/$t" "fuzz/regressions/$t")
  case $t in
    container|decode) seeds+=(spec/vectors/valid spec/vectors/invalid) ;;
    *) seeds+=(spec/vectors/streams) ;;
  esac
  "$build/fuzz/${t}_fuzzer" "$work" "${seeds[@]}" -dict=fuzz/csrbf.dict \
    -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$build/artifacts/$t/" -print_final_stats=1 2>"$build/$t.log"
}
declare -A pid_of
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  echo "== fuzz $t for ${seconds}s"
  run_target "$t" &
  pid_of[$t]=$!
done
status=0
for t in "${targets[@]}"; do
  if ! wait "${pid_of[$t]}"; then
    status=1
    echo "   finding in $t: see $build/$t.log"
    cp "$build/artifacts/$t/"* "fuzz/regressions/$t/" 2>/dev/null || true
  fi
  echo "-- $t"
  grep -E "stat::number_of_executed_units|cov:" "$build/$t.log" | tail -2 || true
done
exit $status
