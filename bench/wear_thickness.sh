#!/bin/sh
# Speed of the archard plugin's bucketed thickness ray cast against the full scan, on closed
# boxes of 384 to 17 408 triangles; writes docs/wear_thickness.csv.
#   bench/wear_thickness.sh       (from the repository root; needs only a C compiler)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/docs}
exe=$(mktemp)
trap 'rm -f "$exe"' EXIT
src=$root/plugins/archard
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wno-unused-function \
  -I"$src" -I"$root/tests/c" -I"$root/libwear/include" "$root/bench/wear_thickness.c" \
  "$src/stepping.c" "$src/recession.c" "$src/measures.c" -lm -o "$exe"
"$exe" > "$out/wear_thickness.csv"
cat "$out/wear_thickness.csv"
