#!/bin/sh
# Thread scaling of libwear's dem on the peer's settled bed (30 000 spheres, EPSD), with and
# without the peer's 1900-triangle tool pushed in at 1 m/s (bench_dem_bed ... tool), for one
# or more OpenMP wait policies.  Each repeat runs, alternating, 1 thread (no OpenMP call at
# all, so the policy does not matter) and then every other thread count under every policy;
# it prints for every run the wall time and the process CPU time of the timed steps and the
# machine's 1-minute load, then the medians and the speedup (median wall time of 1 thread /
# median wall time), per policy and scene.  Meant for a quiet machine with at least 2 free
# cores (about 3 minutes per policy there at the defaults); on a loaded one the wall-clock
# speedup measures the machine, and the CPU times still show the work each run did (with a
# spinning policy they include the spinning).
#   bench/dem_threads.sh [NSTEPS [REPEATS]]   (defaults 2000 and 3; NSTEPS a multiple of 200)
# Environment:
#   BUILD     build directory (default build)
#   BED       the bed (default out/dem_bench/bed.data, made by bench/dem_liggghts.sh)
#   THREADS   thread counts (default "1 2"; 1 is always run, as the reference)
#   POLICIES  OpenMP wait policies to run, each of: default (OMP_WAIT_POLICY unset: what a
#             user gets; GCC's libgomp then spins a while, GOMP_SPINCOUNT, before it sleeps),
#             passive (sleep at once at every wait), active (spin).  Default: the value of
#             OMP_WAIT_POLICY if it is set, else "default".  "default passive active" runs all
#             three in one go, alternating.
#   BASELINE  a directory holding another build's wear-dem.so (e.g. an older commit's): every
#             run is repeated with it, rows marked "base", for a before/after ratio in the same
#             run
#   COUNT_SYNC=1  also count the OpenMP synchronisation points per sub-step (parallel regions
#             x 2 + barriers, by preloading bench/gomp_sync_count.c; GCC's libgomp only)
#   PAIRED=1  each repeat runs 1 thread and the other counts in one process (bench_dem_bed's
#             THREADS list, e.g. "1,2"), their outer steps taking turns, one process per policy:
#             on a machine whose speed drifts from minute to minute (a shared one) the ratio of
#             two such runs is far steadier than that of two runs minutes apart; the table then
#             adds the median of the per-process ratios
#   AUTOGROUP_NICE  e.g. -19: run every measurement in a session of its own whose autogroup has
#             this nice value (Linux with kernel.sched_autogroup_enabled = 1; a negative value
#             needs root).  With autogroups the scheduler shares the cores between sessions
#             first, whatever the class of their tasks, so other sessions' jobs at idle
#             priority (chrt --idle) still take a session's share of a core from a two-thread
#             run (docs/dem_performance.md, "Two threads")
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
bed=${BED:-$root/out/dem_bench/bed.data}
NSTEPS=${1:-2000}
REPEATS=${2:-3}
THREADS=${THREADS:-1 2}
POLICIES=${POLICIES:-${OMP_WAIT_POLICY:-default}}
BASELINE=${BASELINE:-}
COUNT_SYNC=${COUNT_SYNC:-0}
AUTOGROUP_NICE=${AUTOGROUP_NICE:-}
PAIRED=${PAIRED:-0}
[ -f "$bed" ] || { echo "no bed at $bed: run bench/dem_liggghts.sh once (it settles one), or set BED"; exit 1; }
for p in $POLICIES; do
  case $p in default | passive | active) ;; *) echo "POLICIES: '$p': each must be default, passive or active"; exit 1 ;; esac
done
[ -z "$BASELINE" ] || [ -f "$BASELINE/wear-dem.so" ] || { echo "BASELINE=$BASELINE: no wear-dem.so there"; exit 1; }
exe=$build/bench_dem_bed_threads
cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra \
  -I"$root/libwear/include" "$root/bench/dem_bed.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
preload=
if [ "$COUNT_SYNC" = 1 ]; then
  preload=$build/gomp_sync_count.so
  cc -O2 -shared -fPIC -fopenmp "$root/bench/gomp_sync_count.c" -ldl -o "$preload"
fi
log=$(mktemp)
err=$(mktemp)
trap 'rm -f "$log" "$err"' EXIT
# the sub-steps a run makes: the 200-step warm-up and the timed outer steps of 200
substeps=$(( ((NSTEPS + 199) / 200) * 200 + 200 ))
echo "cores online: $(getconf _NPROCESSORS_ONLN), load $(cut -d' ' -f1-3 /proc/loadavg), policies: $POLICIES, GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-unset}, $NSTEPS steps per run, $REPEATS repeats, autogroup nice ${AUTOGROUP_NICE:-unchanged}"
plugins="new:$build/plugins/dem"
[ -n "$BASELINE" ] && plugins="$plugins base:$BASELINE"
# a command in a session of its own with the autogroup nice AUTOGROUP_NICE (or as it is)
session() {
  if [ -n "$AUTOGROUP_NICE" ]; then
    setsid -w sh -c 'echo "$0" > /proc/self/autogroup && exec "$@"' "$AUTOGROUP_NICE" "$@"
  else
    "$@"
  fi
}
# one run: plugin label, plugin dir, scene, threads, policy
run() {
  extra=
  [ "$3" = tool ] && extra="200 tool"
  # shellcheck disable=SC2086 # extra: two words or none
  if [ "$5" = default ]; then
    line=$(session env -u OMP_WAIT_POLICY OMP_NUM_THREADS="$4" LD_PRELOAD="$preload" \
      WEAR_PLUGIN_PATH="$2" "$exe" "$bed" epsd "$NSTEPS" "$4" $extra 2> "$err")
  else
    line=$(session env OMP_WAIT_POLICY="$5" OMP_NUM_THREADS="$4" LD_PRELOAD="$preload" \
      WEAR_PLUGIN_PATH="$2" "$exe" "$bed" epsd "$NSTEPS" "$4" $extra 2> "$err")
  fi
  sync=$(awk -v n="$substeps" '/^gomp_sync_count/ { printf "%.2f", $9 / n }' "$err")
  echo "$line" | awk -v pl="$1" -v sc="$3" -v t="$4" -v po="$5" -v sy="${sync:--}" '{
    for (i = 1; i <= NF; i++) { if ($i == "loop") w = $(i + 1); if ($i == "cpu") c = $(i + 1); if ($i == "load1") l = $(i + 1); if ($i == "Z") z = $(i + 1) }
    printf "%-4s %-7s %-4s threads %s  wall %.2f s  cpu %.2f s  cpu/wall %.2f  sync/substep %s  Z %s  load1 %s\n", pl, po, sc, t, w, c, c / w, sy, z, l }' \
    | tee -a "$log"
}
# paired: one process for 1 thread and the other counts (label, dir, scene, policy); its lines
# are logged as single runs would be, with the process's ratio as field 21
run_paired() {
  extra=
  [ "$3" = tool ] && extra="200 tool"
  list=1
  for t in $THREADS; do [ "$t" = 1 ] || list="$list,$t"; done
  pol=$4
  # shellcheck disable=SC2086 # extra: two words or none
  if [ "$pol" = default ]; then
    out=$(session env -u OMP_WAIT_POLICY LD_PRELOAD="$preload" WEAR_PLUGIN_PATH="$2" "$exe" "$bed" \
      epsd "$NSTEPS" "$list" $extra 2> "$err")
  else
    out=$(session env OMP_WAIT_POLICY="$pol" LD_PRELOAD="$preload" WEAR_PLUGIN_PATH="$2" "$exe" \
      "$bed" epsd "$NSTEPS" "$list" $extra 2> "$err")
  fi
  echo "$out" | awk -v pl="$1" -v sc="$3" -v po="$pol" '{
    for (i = 1; i <= NF; i++) { if ($i == "threads") t = $(i + 1); if ($i == "loop") w = $(i + 1); if ($i == "cpu") c = $(i + 1); if ($i == "load1") l = $(i + 1); if ($i == "speedup") q = $(i + 1) }
    printf "%-4s %-7s %-4s threads %s  wall %.2f s  cpu %.2f s  cpu/wall %.2f  sync/substep -  Z -  load1 %s  paired %s\n", pl, t == 1 ? "-" : po, sc, t, w, c, c / w, l, q }' \
    | tee -a "$log"
}
for r in $(seq 1 "$REPEATS"); do
  for scene in bed tool; do
    if [ "$PAIRED" = 1 ]; then
      for pl in $plugins; do
        for p in $POLICIES; do
          run_paired "${pl%%:*}" "${pl#*:}" "$scene" "$p"
        done
      done
      continue
    fi
    for pl in $plugins; do
      label=${pl%%:*}
      dir=${pl#*:}
      run "$label" "$dir" "$scene" 1 "-"
      for t in $THREADS; do
        [ "$t" = 1 ] && continue
        for p in $POLICIES; do
          run "$label" "$dir" "$scene" "$t" "$p"
        done
      done
    done
  done
done
echo
# fields: 1 plugin, 2 policy, 3 scene, 5 threads, 7 wall, 10 cpu, 15 sync, 19 load
awk -v pols="$POLICIES" -v base="$BASELINE" '
  { key = $1 " " $2 " " $3 " " $5; w[key] = w[key] " " $7; c[key] = c[key] " " $10; s[key] = $15; l[key] = l[key] " " $19; th[$5] = 1
    if ($20 == "paired") pr[key] = pr[key] " " $21 }
  function median(v,   a, n, i, j, t) {
    n = split(v, a, " ");
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  function row(pl, po, sc, t,   key, one) {
    key = pl " " po " " sc " " t;
    if (!(key in w)) return;
    one = pl " - " sc " 1";
    printf "| %s | %s | %s | %d | %.2f | %.2f | %.2f | %s | %s |%s\n", pl, po == "-" ? "(1 thread: none)" : po, sc == "bed" ? "bed" : "bed + tool", t, median(w[key]), median(c[key]), median(w[one]) / median(w[key]), s[key], median(l[key]), (key in pr) ? sprintf(" %.2f (%s) |", median(pr[key]), substr(pr[key], 2)) : (paired ? " |" : "")
  }
  END {
    paired = 0; for (k in pr) paired = 1;
    printf "| plugin | OMP_WAIT_POLICY | scene | threads | wall [s] (median) | cpu [s] (median) | speedup (wall 1 thread / wall) | sync points / sub-step | load1 |%s\n|---|---|---|---|---|---|---|---|---|%s\n", paired ? " speedup in one process: median (each) |" : "", paired ? "---|" : "";
    np = split(pols, P, " "); split("bed tool", S, " "); npl = split(base == "" ? "new" : "new base", PL, " ");
    for (k = 1; k <= 2; k++) for (q = 1; q <= npl; q++) {
      row(PL[q], "-", S[k], 1);
      for (t = 2; t <= 256; t++) if (t in th) for (i = 1; i <= np; i++) row(PL[q], P[i], S[k], t)
    }
  }' "$log"
