#!/usr/bin/env bash
# Shows that the floating-point guard trips: configures tests/fp_guard/project
# (the guard applied as to every library module) with the project's flags,
# which must build, and with each kind of flag spec §1.2 forbids, which must
# fail with the guard's message.
#   check.sh SOURCE_DIR CXX_COMPILER
set -euo pipefail
src=$1
cxx=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
project_flags="-O3 -ffp-contract=off -fno-fast-math"  # the project's (CMakeLists.txt)
failures=0

# build NAME FLAGS: 0 when the guarded project builds with FLAGS and $cxx.
build() {
  local dir="$work/build-$(basename "$cxx")"
  cmake -S "$src/tests/fp_guard/project" -B "$dir" -DCSRBF_SOURCE_DIR="$src" \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=$2" \
    >"$work/$1.log" 2>&1 &&
    cmake --build "$dir" --clean-first >>"$work/$1.log" 2>&1
}
expect_pass() {
  if build "$1" "$2"; then echo "ok: $1 builds"; else
    echo "FAIL: $1 ($2) should build:"; cat "$work/$1.log"; failures=$((failures + 1)); fi
}
# expect_trip NAME FLAGS MESSAGE: the build fails and says MESSAGE.
expect_trip() {
  if build "$1" "$2"; then
    echo "FAIL: $1 ($2) built; the guard should have refused it"; failures=$((failures + 1))
  elif grep -q -- "$3" "$work/$1.log"; then
    echo "ok: $1 refused: $(grep -m1 -o -- "$3.*" "$work/$1.log" | cut -c1-110)"
  else
    echo "FAIL: $1 ($2) failed without the guard's message '$3':"; cat "$work/$1.log"
    failures=$((failures + 1))
  fi
}

expect_pass "project flags" "$project_flags"
expect_trip "fast-math" "$project_flags -ffast-math" "csrbf: -ffast-math"
expect_trip "finite-math-only" "$project_flags -ffinite-math-only" "csrbf: -ffinite-math-only"
case "$(uname -m)" in
  x86_64 | i?86)
    expect_trip "x87 arithmetic" "$project_flags -mfpmath=387" "csrbf: excess precision"
    # 32-bit x86 defaults to x87 (needs gcc-multilib; the CI's 32-bit stage uses SSE2).
    if echo 'int main() {}' | "$cxx" -m32 -x c++ - -o "$work/m32" 2>/dev/null; then
      expect_trip "32-bit x86 (x87 default)" "$project_flags -m32" "csrbf: excess precision"
    else
      echo "skipped: 32-bit x86 (no -m32 toolchain)"
    fi
    # Contraction has no macro: the probe, built with these flags, must catch
    # it at run time, so the CPU must have the FMA instructions it runs.
    if grep -qw fma /proc/cpuinfo; then
      expect_trip "FMA contraction" "$project_flags -ffp-contract=fast -mfma" "fused multiply-add"
    else
      echo "skipped: FMA contraction (this CPU has no FMA, so nothing can be contracted)"
    fi
    ;;
  *) echo "skipped: x87 and FMA cases (x86 only)" ;;
esac
# Clang announces none of -funsafe-math-optimizations' parts: the probe again.
if command -v clang++-14 >/dev/null; then
  cxx=$(command -v clang++-14)
  expect_pass "clang, project flags" "$project_flags"
  expect_trip "clang unsafe math" "$project_flags -funsafe-math-optimizations" "reassociation"
fi
if [ "$failures" -ne 0 ]; then echo "fp_guard: $failures failures"; exit 1; fi
echo "fp_guard: ok"
