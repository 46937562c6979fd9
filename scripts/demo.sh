#!/usr/bin/env bash
# Fresh Debian 12 -> the main job: installs the dependencies, builds the tools,
# encodes a model, decodes it, and prints sizes, bits per point and PSNR; then
# installs the Python module into .venv and runs examples/python_quickstart.py.
#
#   bash scripts/demo.sh              # ../shared/data/bunny.ply if present, else a built-in torus
#   bash scripts/demo.sh MODEL.ply    # your own model
#   POINTS=10000 bash scripts/demo.sh # how many points to keep (default 5000)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${CSRBF_BUILD_DIR:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCSRBF_PYTHON=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target csrbf-enc csrbf-dec csrbf-info csrbf_python >/dev/null
input=${1:-}
if [ -z "$input" ]; then
  if [ -f ../shared/data/bunny.ply ]; then input=../shared/data/bunny.ply; else input=builtin:torus; fi
fi
mkdir -p out
echo "== encode $input"
"$build/tools/csrbf-enc" "$input" -o out/demo.csrbf --points "${POINTS:-5000}" -f -v
echo "== decode"
"$build/tools/csrbf-dec" out/demo.csrbf -o out/demo-decoded.ply --centers out/demo-centers.ply -f -v
echo "== inspect"
"$build/tools/csrbf-info" out/demo.csrbf --psnr "$input"
echo "== wrote out/demo.csrbf, out/demo-decoded.ply (points + normals), out/demo-centers.ply (centers + lambda)"
echo "== python: install the module into ${CSRBF_VENV:-.venv} and run examples/python_quickstart.py"
bash scripts/install-python.sh "$build"
model=()
if [ "${input#builtin:}" = "$input" ]; then model=("$input"); fi
"${CSRBF_VENV:-.venv}/bin/python" examples/python_quickstart.py "${model[@]}" --points "${POINTS:-5000}" --out out
