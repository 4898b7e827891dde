#!/bin/sh
# Error against wall time of the archard effect's step controls (max_step and so the number of
# windows, the rate test, recession_fraction, the mesh) on the ball-on-flat scar at 5 km;
# writes docs/wear_accuracy.csv and docs/wear_accuracy.svg.
#   bench/wear_accuracy.sh [--quick]       (from the repository root, after meson compile)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/docs}
exe=$build/bench_wear_accuracy
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Wno-unused-function \
  -I"$root/libwear/include" -I"$root/tests/c" -I"$root/tests/c/plugins_archard" "$root/bench/wear_accuracy.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
WEAR_PLUGIN_PATH="$build/plugins/archard" "$exe" "$@" > "$out/wear_accuracy.csv"
python3 "$root/bench/wear_plot.py" "$out/wear_accuracy.csv" "$out/wear_accuracy.svg"
echo "wrote $out/wear_accuracy.csv and $out/wear_accuracy.svg"
