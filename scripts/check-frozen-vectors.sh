#!/usr/bin/env bash
# Checks that the conformance vectors of the frozen format (spec §2.3) are the
# ones spec/vectors/SHA256SUMS lists: every listed file present with its
# digest, and no file in spec/vectors that the list does not name. A vector
# is added by appending its line (scripts/check-frozen-vectors.sh --add FILE);
# a listed vector is never changed or removed. Exit 0 ok, 1 mismatch, 2 usage.
set -euo pipefail
cd "$(dirname "$0")/../spec/vectors"
case "${1:-}" in
  --help) sed -n '2,7s/^# \{0,1\}//p' "$0"; exit 0 ;;
  --add)
    [ $# -ge 2 ] || { echo "check-frozen-vectors: --add needs FILE..." >&2; exit 2; }
    shift
    for f in "$@"; do
      f=${f#spec/vectors/}
      grep -q "  $f\$" SHA256SUMS && { echo "check-frozen-vectors: $f is already listed" >&2; exit 1; }
      sha256sum "$f" >> SHA256SUMS
    done
    exit 0 ;;
  "") ;;
  *) echo "usage: check-frozen-vectors.sh [--help | --add FILE...]" >&2; exit 2 ;;
esac
status=0
sha256sum --quiet --strict -c SHA256SUMS || status=1
unlisted=$(comm -23 <(find . -type f ! -name SHA256SUMS ! -name README.md | sed 's|^\./||' | LC_ALL=C sort) \
                    <(sed 's/^[0-9a-f]*  //' SHA256SUMS | LC_ALL=C sort))
if [ -n "$unlisted" ]; then
  echo "check-frozen-vectors: not in spec/vectors/SHA256SUMS (add with --add):" >&2
  echo "$unlisted" >&2
  status=1
fi
[ $status = 0 ] && echo "check-frozen-vectors: $(wc -l < SHA256SUMS) vectors as frozen"
exit $status
