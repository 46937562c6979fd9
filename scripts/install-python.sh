#!/usr/bin/env bash
# Installs the Python module csrbf from this checkout into a virtual
# environment, with Debian's build tools only (no package index is needed):
#
#   bash scripts/install-python.sh [BUILD_DIR]
#
# The venv is .venv (or $CSRBF_VENV), made from Debian's /usr/bin/python3 with
# --system-site-packages so that it sees python3-numpy; pip builds the module
# with --no-build-isolation (Debian's setuptools and wheel) and --no-index.
# BUILD_DIR is a CMake tree to reuse (only the module target is built there);
# without it, setup.py configures build/python-module. Then:
#
#   .venv/bin/python -c 'import csrbf'     # or: . .venv/bin/activate
#
# For Debian's system interpreter instead (as root, outside any venv):
#   /usr/bin/python3 -m pip install --break-system-packages --no-build-isolation --no-index .
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${CSRBF_VENV:-.venv}
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
build=${1:-}
if [ -n "$build" ]; then build=$(cd "$build" && pwd); fi
CSRBF_BUILD_DIR=${build:-build/python-module} "$venv/bin/python" -m pip install -q \
  --no-build-isolation --no-index --disable-pip-version-check .
echo "install-python: csrbf $("$venv/bin/python" -c 'import csrbf; print(csrbf.__version__)') in $venv" \
  "(use $venv/bin/python, or . $venv/bin/activate)"
