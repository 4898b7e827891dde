#!/bin/sh
# libwear's dem against LIGGGHTS-PUBLIC 3.8.0 on the peer's settled bed (30 000 spheres,
# ../shared/peers/liggghts/README.md), one core each, in the same run, alternating, REPEATS
# times per rolling model the two codes share (LIGGGHTS epsd2 = our epsd, cdt = our rvd).
#   bench/dem_liggghts.sh [NSTEPS [REPEATS]]      (from the repository root, after meson compile)
# Environment: BUILD (default build), OUT (default out/dem_bench: the bed and the logs, not in
# git), PEER (the peer's input scripts; default ../shared/peers/liggghts next to the checkout),
# TSETTLE (simulated settling time of a new bed, default 0.12 s), THREADS (ours, extra runs with
# this many threads after the single-core ones; default none).
# The bed is made once (LIGGGHTS in.settle on 2 MPI ranks, ~10 min) and kept in OUT; both codes
# start every run from its bed.data (positions, velocities, spins; no contact history).
# Prints every run and a table of medians: particle-steps/s of each code and the ratio ours /
# LIGGGHTS, the machine's 1-minute load at each run.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/out/dem_bench}
peer=${PEER:-$root/../shared/peers/liggghts}
[ -d "$peer" ] || peer=$root/../../shared/peers/liggghts
NSTEPS=${1:-2000}
REPEATS=${2:-3}
TSETTLE=${TSETTLE:-0.12}
THREADS=${THREADS:-}
command -v liggghts > /dev/null || { echo "liggghts not found (apt-get install liggghts)"; exit 1; }
[ -f "$peer/in.bench" ] || { echo "peer scripts not found in $peer (set PEER)"; exit 1; }
mkdir -p "$out"
exe=$build/bench_dem_bed
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra \
  -I"$root/libwear/include" "$root/bench/dem_bed.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
cd "$out"
cp "$peer"/in.* .
mpi="mpirun -np 2"
[ "$(id -u)" = 0 ] && mpi="mpirun --allow-run-as-root -np 2"
if [ ! -f bed_epsd2.restart ]; then
  echo "settling a new bed (LIGGGHTS, 2 ranks, $TSETTLE s simulated)..."
  $mpi liggghts -in in.settle -var ROLL epsd2 -var TSETTLE "$TSETTLE" -log settle.log > settle.out 2>&1
fi
[ -f bed.data ] || liggghts -in in.todata -var BED bed_epsd2.restart -var OUT bed.data -log none \
  > todata.log 2>&1
results=$out/results.txt
: > "$results"
peer_run() { # rolling rep
  log=liggghts_$1_$2.log
  OMP_NUM_THREADS=1 liggghts -in in.bench -var READCMD read_data -var BED bed.data -var ROLL "$1" \
    -var NSTEPS "$NSTEPS" -var WTAG "_$1" -log none > "$log" 2>&1
  line=$(grep "Loop time" "$log" | tail -1)
  loop=$(echo "$line" | awk '{print $4}')
  atoms=$(echo "$line" | awk '{for(i=1;i<=NF;i++) if($i=="with") print $(i+1)}')
  z=$(awk '$1 ~ /^[0-9]+$/ && NF == 6 {zz = $5; ke = $3} END {print zz, ke}' "$log")
  awk -v m="$1" -v L="$loop" -v N="$NSTEPS" -v A="$atoms" -v z="$z" \
    -v ld="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN{split(z, q, " "); printf "liggghts %-5s threads 1 atoms %d  Z %.2f  ke %.3e J  loop %.2f s  %.3e particle-steps/s  load1 %s\n", m, A, q[1], q[2], L, A*N/L, ld}' \
    | tee -a "$results"
}
ours_run() { # rolling threads
  OMP_NUM_THREADS=$2 WEAR_PLUGIN_PATH="$build/plugins/dem" "$exe" bed.data "$1" "$NSTEPS" "$2" \
    | tee -a "$results"
}
for r in $(seq 1 "$REPEATS"); do
  for pair in "epsd2 epsd" "cdt rvd"; do
    set -- $pair
    peer_run "$1" "$r"
    ours_run "$2" 1
  done
done
if [ -n "$THREADS" ]; then
  for r in $(seq 1 "$REPEATS"); do
    ours_run epsd 1
    ours_run epsd "$THREADS"
  done
fi
echo
echo "medians of $REPEATS runs, $NSTEPS steps, one core each (same run, alternating):"
awk '
  { for (i = 1; i <= NF; i++) if ($i == "particle-steps/s") rate = $(i - 1);
    key = $1 " " $2 " " $4; v[key] = v[key] " " rate }
  function median(s,   a, n, i, j, t) {
    n = split(s, a, " ");
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  END {
    printf "| model (LIGGGHTS / libwear) | LIGGGHTS M/s | libwear M/s | ratio |\n|---|---|---|---|\n";
    split("epsd2 epsd cdt rvd", m, " ");
    for (k = 1; k <= 4; k += 2) {
      a = median(v["liggghts " m[k] " 1"]); b = median(v["libwear " m[k + 1] " 1"]);
      printf "| %s / %s | %.2f | %.2f | %.2f |\n", m[k], m[k + 1], a / 1e6, b / 1e6, b / a
    }
    for (key in v) if (key ~ /^libwear epsd/ && key !~ / 1$/) {
      split(key, q, " "); printf "libwear epsd, %s threads: %.2f M/s (x %.2f over 1 thread)\n", q[3], median(v[key]) / 1e6, median(v[key]) / median(v["libwear epsd 1"])
    }
  }' "$results"
