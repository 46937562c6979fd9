#!/usr/bin/env bash
# clang-format-14 check (.clang-format) of the folders already in the house
# format. The rest of the tree predates .clang-format: a folder joins the list
# once it is formatted (`clang-format-14 -i` on it, in a commit of its own,
# when nobody else is editing it). DEVELOPERS.md, "Formatting and static
# checks".
#   bash scripts/check-format.sh          check (CI)
#   bash scripts/check-format.sh --fix    format the listed folders in place
set -euo pipefail
cd "$(dirname "$0")/.."
folders=(
  capi
  format/fp_guard
  tests/capi
  tests/conformance
  tests/fp_guard
  tests/install
)
mapfile -t files < <(find "${folders[@]}" -type f \( -name '*.c' -o -name '*.cc' -o -name '*.h' \) | sort)
if [ "${1:-}" = --fix ]; then
  clang-format-14 -i "${files[@]}"
  exit 0
fi
clang-format-14 --dry-run --Werror "${files[@]}"
echo "check-format: ${#files[@]} files in ${#folders[@]} folders follow .clang-format"
