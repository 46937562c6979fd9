#!/usr/bin/env bash
# Lists the encoder code inside the decoder-only library and the decoding
# tools. Exit 0 when there is none, 1 when it lists some, 2 on a usage error.
#   bash scripts/check-dec-symbols.sh [BUILD]
# BUILD (default build/release, scripts/test.sh's release build, which runs
# this right after building) holds libcsrbfcodec_dec.a, libcsrbfcodec.a and
# tools/csrbf-dec, tools/csrbf-info. Checked with nm:
#  - libcsrbfcodec_dec.a defines no function that encodes (Encode*, the range
#    encoder, the container writer, quantization) and calls no zstd compressor;
#  - csrbf-dec and csrbf-info define no function that only the encoder side
#    of libcsrbfcodec.a defines (the */encode/ modules and the fitter: what
#    libcsrbfcodec.a defines and libcsrbfcodec_dec.a does not), nor the
#    encoder functions above, and call no zstd compressor.
# The encoding halves live in the */encode/ modules and fit/ (DEVELOPERS.md,
# "Layout and dependency direction").
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = --help ] || [ $# -gt 1 ]; then
  sed -n '2,15s/^# \{0,1\}//p' "$0"
  [ "${1:-}" = --help ] && exit 0 || exit 2
fi
build=${1:-build/release}
library=$build/libcsrbfcodec_dec.a
full=$build/libcsrbfcodec.a
tools=("$build/tools/csrbf-dec" "$build/tools/csrbf-info")
for f in "$library" "$full" "${tools[@]}"; do
  if [ ! -f "$f" ]; then
    echo "check-dec-symbols: no $f (build csrbfcodec_dec, csrbfcodec, csrbf-dec and csrbf-info first)" >&2
    exit 2
  fi
done
encoder='csrbf::([a-z_]+::)*(Encode[A-Za-z]*\(|[A-Za-z]+::Encode[A-Za-z]*\(|RangeEncoder::|ContainerWriter::|QuantizeAndMerge\()'
compressor='ZSTD_(compress|createCCtx|initCStream|endStream|CCtx_|CStream)'
# Global functions (T) of the encoder-only objects, mangled.
strong() { nm --defined-only "$1" 2>/dev/null | awk '$2 == "T" { print $3 }' | sort -u; }
encoder_only=$(comm -23 <(strong "$full") <(strong "$library"))
found=$(
  {
    # nm -A prints "LIBRARY:MEMBER.o:ADDRESS TYPE NAME"; T and W are defined
    # functions (demangled names hold spaces, so sed, not fields).
    nm -A -C --defined-only "$library" |
      sed -nE "s/^[^:]*:([^:]*):[0-9a-f]* [TW] ($encoder.*)$/\1: defines \2/p"
    nm -A --undefined-only "$library" |
      sed -nE "s/^[^:]*:([^:]*): *U ($compressor[A-Za-z_]*)$/\1: calls \2/p"
    for t in "${tools[@]}"; do
      name=$(basename "$t")
      # In an executable the library's functions are T (global) or t.
      nm --defined-only "$t" | awk '$2 == "T" || $2 == "t" { print $3 }' | sort -u |
        comm -12 - <(echo "$encoder_only") | c++filt | sed "s/^/$name: defines /"
      # The tools' own code (csrbf::tools, which has EncodePng) aside.
      nm -C --defined-only "$t" | grep -v ' csrbf::tools::' |
        sed -nE "s/^[0-9a-f]* [TtWw] ($encoder.*)$/$name: defines \1/p"
      nm --undefined-only "$t" |
        sed -nE "s/^ *U ($compressor[A-Za-z_@.0-9]*)$/$name: calls \1/p"
    done
  } | sort -u
)
if [ -z "$found" ]; then
  echo "check-dec-symbols: $library, csrbf-dec and csrbf-info hold no encoder code"
  exit 0
fi
echo "$found"
echo "check-dec-symbols: $(echo "$found" | wc -l) encoder symbols in" \
  "$(echo "$found" | cut -d: -f1 | sort -u | wc -l) objects or tools"
exit 1
