#!/usr/bin/env bash
# Lists the encoder code inside the decoder-only library: the functions it
# defines that encode (Encode*, the range encoder, the container writer,
# quantization) and the zstd compressor functions it calls. Exit 0 when there
# are none, 1 when it lists some, 2 on a usage error.
#   bash scripts/check-dec-symbols.sh [LIBRARY]
# LIBRARY defaults to build/release/libcsrbfcodec_dec.a (scripts/test.sh's
# release build, which runs this check right after building). The encoding
# halves live in the */encode/ modules (DEVELOPERS.md, "Layout and dependency
# direction").
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = --help ] || [ $# -gt 1 ]; then
  sed -n '2,10s/^# \{0,1\}//p' "$0"
  [ "${1:-}" = --help ] && exit 0 || exit 2
fi
library=${1:-build/release/libcsrbfcodec_dec.a}
if [ ! -f "$library" ]; then
  echo "check-dec-symbols: no $library (build the csrbfcodec_dec target first)" >&2
  exit 2
fi
# nm -A prints "LIBRARY:MEMBER.o:ADDRESS TYPE NAME"; T and W are defined
# functions (demangled names hold spaces, so sed, not fields).
encoder='csrbf::([a-z_]+::)*(Encode[A-Za-z]*\(|[A-Za-z]+::Encode[A-Za-z]*\(|RangeEncoder::|ContainerWriter::|QuantizeAndMerge\()'
compressor='ZSTD_(compress|createCCtx|initCStream|endStream|CCtx_|CStream)'
found=$(
  {
    nm -A -C --defined-only "$library" |
      sed -nE "s/^[^:]*:([^:]*):[0-9a-f]* [TW] ($encoder.*)$/\1: defines \2/p"
    nm -A --undefined-only "$library" |
      sed -nE "s/^[^:]*:([^:]*): *U ($compressor[A-Za-z_]*)$/\1: calls \2/p"
  } | sort -u
)
if [ -z "$found" ]; then
  echo "check-dec-symbols: $library holds no encoder code"
  exit 0
fi
echo "$found"
echo "check-dec-symbols: $(echo "$found" | wc -l) encoder symbols in" \
  "$(echo "$found" | cut -d: -f1 | sort -u | wc -l) objects of $library"
exit 1
