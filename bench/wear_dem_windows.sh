#!/bin/sh
# Worn disc under a DEM bed against the number of DEM windows (real dem effect); writes
# docs/wear_dem_windows.csv.
#   bench/wear_dem_windows.sh       (from the repository root, after meson compile, dem built)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/docs}
exe=$build/bench_wear_dem_windows
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Wno-unused-function \
  -I"$root/libwear/include" -I"$root/tests/c" -I"$root/tests/c/plugins_archard" "$root/bench/wear_dem_windows.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
WEAR_PLUGIN_PATH="$build/plugins/archard:$build/plugins/dem" WEAR_DATA_PATH="$root/data" \
  "$exe" > "$out/wear_dem_windows.csv"
cat "$out/wear_dem_windows.csv"
