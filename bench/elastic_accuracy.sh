#!/bin/sh
# Error against wall time and memory of the elastic plugin, P1 against P2 over mesh size, on
# NAFEMS LE10 and LE1, the Lamé cylinder and a chisel-sized part; writes
# docs/elastic_accuracy.csv, docs/elastic_accuracy.svg and docs/elastic_accuracy.log (the
# chisel's reference values), and, where CalculiX is installed (apt-get install calculix-ccx),
# runs it on the same LE10 meshes: docs/elastic_peer_ccx.csv.
#   bench/elastic_accuracy.sh [--quick] [--only-chisel] [--chisel-mesh FILE
#       [--chisel-fixed REGIONS] [--chisel-traction 'region: tx, ty, tz'] [--chisel-probe x,y,z]
#       [--chisel-zones ZONES] [--chisel-levels P1,P2]]
# (from the repository root, after meson compile).  Without --chisel-mesh the chisel case is a
# 250 x 50 x 20 mm plate meshed by the core (bench/elastic_accuracy.c says how); FILE is any
# tetrahedral mesh meshio reads (.vtu, .msh, ...), regions "mount" (held) and "tip" (loaded) by
# default; ZONES is the elastic effect's `zones` (the carbide tip), P1,P2 the refinement levels
# of FILE (default 3,2; bench/elastic_chisel.sh runs the real chisel).  Runs on one core
# (OMP/OpenBLAS threads 1) so timings compare across machines and runs.  ELASTIC_MAX_DOFS
# (default 400000) skips larger chisel meshes.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/docs}
exe=$build/bench_elastic_accuracy
dump=$(mktemp -d)
trap 'rm -rf "$dump"' EXIT
# --chisel-mesh FILE becomes --chisel-text (converted with meshio); the rest passes through
args=""
while [ $# -gt 0 ]; do
  case $1 in
    --chisel-mesh)
      python3 "$root/bench/elastic_mesh_text.py" "$2" "$dump/chisel.txt"
      set -- "$@" --chisel-text "$dump/chisel.txt"
      shift 2 ;;
    --chisel-text) # already converted (from the case above): keep, and stop rotating
      args="$args|$1|$2"; shift 2 ;;
    *) args="$args|$1"; shift ;;
  esac
done
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra \
  -I"$root/libwear/include" "$root/bench/elastic_accuracy.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
IFS='|'
# shellcheck disable=SC2086
set -- ${args#|}
unset IFS
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 WEAR_PLUGIN_PATH="$build/plugins/elastic" \
  ELASTIC_DUMP_DIR="$dump" "$exe" "$@" > "$out/elastic_accuracy.csv" 2> "$out/elastic_accuracy.log"
cat "$out/elastic_accuracy.log" >&2
python3 "$root/bench/elastic_plot.py" "$out/elastic_accuracy.csv" "$out/elastic_accuracy.svg"
echo "wrote $out/elastic_accuracy.csv, $out/elastic_accuracy.log and $out/elastic_accuracy.svg"
if command -v ccx > /dev/null && ls "$dump"/le10_k*.txt > /dev/null 2>&1; then
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 WEAR_PLUGIN_PATH="$build/plugins/elastic" \
    python3 "$root/bench/elastic_peer_ccx.py" "$dump" "$exe" > "$out/elastic_peer_ccx.csv"
  echo "wrote $out/elastic_peer_ccx.csv"
elif ! command -v ccx > /dev/null; then
  echo "ccx not found: no peer comparison (apt-get install calculix-ccx)"
fi
