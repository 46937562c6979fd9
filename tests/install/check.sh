#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then builds and runs a
# consumer through find_package(csrbfcodec) and through pkg-config.
set -euo pipefail
build=$1
src=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
pc_path="$work/prefix/lib/pkgconfig:$work/prefix/lib/x86_64-linux-gnu/pkgconfig"
cmake -S "$src" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
# The example application decodes a conformance vector and evaluates it.
"$work/consumer/evaluate_decoded" "$src/../../spec/vectors/valid/003-sphere-300.csrbf"
PKG_CONFIG_PATH="$pc_path" \
  c++ -std=c++20 "$src/consumer.cc" -o "$work/pc_consumer" \
  $(PKG_CONFIG_PATH="$pc_path" pkg-config --cflags --libs --static csrbfcodec)
# Linked against libcsrbfcodec.so in a non-system prefix: tell the loader where.
LD_LIBRARY_PATH="$work/prefix/lib:$work/prefix/lib/x86_64-linux-gnu" "$work/pc_consumer"
# The C examples: built by CMake above, and by a plain C compiler with pkg-config.
"$work/consumer/c_consumer"
"$work/consumer/c_consumer_static"
"$work/consumer/c_decode_consumer" "$src/../../spec/vectors/valid/003-sphere-300.csrbf"
cc -std=c99 -pedantic-errors -Wall -Werror "$src/c_consumer.c" -o "$work/pc_c_consumer" \
  $(PKG_CONFIG_PATH="$pc_path" pkg-config --cflags --libs csrbfcodec) -lm
LD_LIBRARY_PATH="$work/prefix/lib:$work/prefix/lib/x86_64-linux-gnu" "$work/pc_c_consumer"
# Decoding only, through csrbfcodec_dec.pc (the static decoder-only library).
cc -std=c99 -pedantic-errors -Wall -Werror -DCSRBF_DECODE_ONLY "$src/c_consumer.c" \
  -o "$work/pc_c_decode_consumer" $(PKG_CONFIG_PATH="$pc_path" pkg-config --cflags --libs csrbfcodec_dec)
"$work/pc_c_decode_consumer" "$src/../../spec/vectors/valid/003-sphere-300.csrbf"
for t in csrbf-enc csrbf-dec csrbf-info; do
  if [ -e "$build/tools/$t" ] && [ ! -x "$work/prefix/bin/$t" ]; then echo "missing installed tool $t"; exit 1; fi
done
echo "install check: ok"
