#!/bin/sh
# Issue #4's chisel study on the real chisel point: the geometry plugin's seed-000 chisel
# (bench/elastic_chisel_mesh.py, coarse target edge) written to a .vtu, then
# bench/elastic_accuracy.sh's file case on it: held at the bolt-hole walls (mount), a traction on
# the carbide tip region giving the total force FORCE, the carbide as a zones box (E 600 GPa),
# P1 and P2 on the mesh refined by splitting every tet into 8, error of the mean tip
# displacement and of von Mises at a top-face node against the Richardson extrapolation of the
# three finest P2 levels.  Writes docs/elastic_chisel.csv, docs/elastic_chisel.log and
# docs/elastic_chisel.svg.
#   bench/elastic_chisel.sh [TARGET_EDGE_m (0.008)] [LEVELS 'P1,P2' (4,3)] [FORCE 'Fx,Fy,Fz' N
#       (-1000,0,-500)]
# (from the repository root, after meson compile with elastic and geometry on).  One thread.
# The defaults take about 6 minutes on a loaded 2-core machine and a peak of 9 GB (the finest
# P2 and P1 levels, 1.1 M equations each); ELASTIC_MAX_DOFS (here 1300000) skips larger levels.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/docs}
target=${1:-0.008}
levels=${2:-4,3}
force=${3:--1000,0,-500}
export ELASTIC_MAX_DOFS=${ELASTIC_MAX_DOFS:-1300000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export PYTHONPATH="$build${PYTHONPATH:+:$PYTHONPATH}" WEAR_DATA_PATH="$root/data"
export WEAR_PLUGIN_PATH="$build/plugins/geometry:$build/plugins/elastic:$build/plugins/remesh"
OMP_NUM_THREADS=1 python3 "$root/bench/elastic_chisel_mesh.py" "$tmp/chisel.vtu" "$target" \
  "$force" > "$tmp/args" 2> "$tmp/mesh.log"
cat "$tmp/mesh.log" >&2
get() { sed -n "s/^$1=//p" "$tmp/args"; }
start=$(date +%s)
OUT=$tmp BUILD=$build "$root/bench/elastic_accuracy.sh" --only-chisel \
  --chisel-mesh "$tmp/chisel.vtu" --chisel-fixed "$(get fixed)" \
  --chisel-traction "$(get traction)" --chisel-probe "$(get probe)" \
  --chisel-zones "$(get zones)" --chisel-levels "$levels" > /dev/null
cp "$tmp/elastic_accuracy.csv" "$out/elastic_chisel.csv"
{
  echo "bench/elastic_chisel.sh $target $levels $force ($(($(date +%s) - start)) s)"
  cat "$tmp/mesh.log"
  # the converted mesh lies in a temporary folder: keep its name only
  sed 's|([^ ]*/chisel\.txt)|(chisel.vtu)|' "$tmp/elastic_accuracy.log"
} > "$out/elastic_chisel.log"
python3 "$root/bench/elastic_chisel_plot.py" "$out/elastic_chisel.csv" "$out/elastic_chisel.svg"
echo "wrote $out/elastic_chisel.csv, $out/elastic_chisel.log and $out/elastic_chisel.svg"
