#!/bin/sh
# Error against wall time and memory of the elastic plugin, P1 against P2 over mesh size, on
# NAFEMS LE10 and the Lamé cylinder; writes docs/elastic_accuracy.csv and docs/elastic_accuracy.svg,
# and, where CalculiX is installed (apt-get install calculix-ccx), runs it on the same LE10
# meshes: docs/elastic_peer_ccx.csv.
#   bench/elastic_accuracy.sh [--quick]       (from the repository root, after meson compile)
# Runs on one core (OMP/OpenBLAS threads 1) so timings compare across machines and runs.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/docs}
exe=$build/bench_elastic_accuracy
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra \
  -I"$root/libwear/include" "$root/bench/elastic_accuracy.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
dump=$(mktemp -d)
trap 'rm -rf "$dump"' EXIT
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 WEAR_PLUGIN_PATH="$build/plugins/elastic" \
  ELASTIC_DUMP_DIR="$dump" "$exe" "$@" > "$out/elastic_accuracy.csv"
python3 "$root/bench/elastic_plot.py" "$out/elastic_accuracy.csv" "$out/elastic_accuracy.svg"
echo "wrote $out/elastic_accuracy.csv and $out/elastic_accuracy.svg"
if command -v ccx > /dev/null; then
  python3 "$root/bench/elastic_peer_ccx.py" "$dump" > "$out/elastic_peer_ccx.csv"
  echo "wrote $out/elastic_peer_ccx.csv"
else
  echo "ccx not found: no peer comparison (apt-get install calculix-ccx)"
fi
