#!/usr/bin/env bash
# Installs everything libcsrbfcodec needs to build, test and benchmark on Debian 12.
# Idempotent: packages already present are left alone, so the README commands and
# .ci/run can both call it on every run.
#
# Optional: CSRBF_WITH_VTK=1 also installs libvtk9-dev (large) for the decimation
# baselines of csrbf-bench; the build enables that part only when VTK is found.
# CSRBF_WITH_OPEN3D=1 installs python3-open3d (large), which
# examples/python_quickstart.py then hands its mesh to.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev       # sparse solvers, small dense algebra (fit/)
  libzstd-dev zstd    # fast lossless coefficient mode; baseline in benchmarks
  libnanoflann-dev    # kd-tree radius and kNN searches (fit/)
  libgtest-dev libgmock-dev   # unit tests
  libbenchmark-dev    # throughput benchmarks
  libdraco-dev draco  # the point-cloud baseline the benchmarks compare against
  clang-14 libclang-rt-14-dev  # libFuzzer targets and sanitizer builds
  xz-utils p7zip-full fpzip-utils # general-purpose and float baselines for the coefficient benchmark
  python3             # tests check that the tools' --json output parses
  libpng-dev          # csrbf-dec --render writes PNG (tools/common/render.cc)
  emscripten nodejs   # the WebAssembly decoder and its tests (wasm/, web/, scripts/build-web.sh)
  # The Python module (python/, scripts/install-python.sh): pybind11, and pip
  # building it offline into a venv that sees Debian's numpy; pytest and mypy
  # for its tests.
  pybind11-dev python3-dev python3-venv python3-pip python3-setuptools python3-wheel
  python3-numpy python3-pytest python3-mypy
)
# npm comes with some nodejs builds; Debian's nodejs needs the npm package.
if ! command -v npm >/dev/null; then packages+=(npm); fi
if [ "${CSRBF_WITH_VTK:-0}" = 1 ]; then packages+=(libvtk9-dev); fi
if [ "${CSRBF_WITH_OPEN3D:-0}" = 1 ]; then packages+=(python3-open3d); fi

# Chromium runs the viewer's browser test (web/test/browser.test.js), which
# skips, saying so, where it cannot be installed.
optional=(chromium)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
missing_optional=()
for p in "${optional[@]}"; do
  installed "$p" || missing_optional+=("$p")
done
if [ ${#missing[@]} -eq 0 ] && [ ${#missing_optional[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
$SUDO apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
for p in "${missing_optional[@]}"; do
  echo "install-deps: installing optional $p"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$p" >/dev/null ||
    echo "install-deps: could not install $p; the tests that need it will skip"
done
echo "install-deps: done"
