#!/bin/sh
# Where a step of libwear's dem goes with threads = 1, split into what the threaded path runs
# in parallel and what stays serial, from a perf profile of the peer's bed (bench_dem_bed,
# EPSD) with and without the peer's tool; prints the serial fraction s and Amdahl's bound on
# the 2-thread speedup, 1 / (s + (1 - s) / 2), for each scene.
#   bench/dem_amdahl.sh [NSTEPS]   (default 1000; needs perf; the bed from bench/dem_liggghts.sh)
# Environment: BUILD (default build), BED (default out/dem_bench/bed.data).
# perf samples CPU time, so the split does not depend on what else the machine runs.  The
# set-up (reading the bed, the contact count at the end) is left out by symbol.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
bed=${BED:-$root/out/dem_bench/bed.data}
NSTEPS=${1:-1000}
[ -f "$bed" ] || { echo "no bed at $bed: run bench/dem_liggghts.sh once, or set BED"; exit 1; }
command -v perf > /dev/null || { echo "perf not found"; exit 1; }
exe=$build/bench_dem_bed_prof
cc -O2 -g -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra \
  -I"$root/libwear/include" "$root/bench/dem_bed.c" \
  -L"$build/libwear" -lwear -lm -Wl,-rpath,"$build/libwear" -o "$exe"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in bed tool; do
  extra=
  [ "$scene" = tool ] && extra="200 tool"
  # shellcheck disable=SC2086 # extra: two words or none
  OMP_NUM_THREADS=1 WEAR_PLUGIN_PATH="$build/plugins/dem" perf record -q -F 499 -o "$tmp/$scene.data" \
    "$exe" "$bed" epsd "$NSTEPS" 1 $extra > "$tmp/$scene.out" 2> /dev/null
  perf report -i "$tmp/$scene.data" --stdio --no-children --sort symbol -q 2> /dev/null \
    | awk -v sc="$scene" '
    # parallel with threads > 1: the pair pass, the walls pass and what they call, the kicks
    # and the drift (the serial loop calls dem_kick, dem_drift; need_rebuild, where it is not
    # inlined into dem_step, whose own samples count as serial, and its fmax); the pair list
    # of a rebuild and its carried histories (built by the team, ranges of cells); a call through
    # the PLT counts as its function; the names of older builds kept
    function par(f) { return f ~ /^(pairs_serial|pairs_threaded|pairs_whole|pairs_team|block_pairs|pair_force|dem_hertz|dem_hertz_inline|dem_rolling|dem_rolling_epsd|walls_range|walls_pass|walls_serial|walls_team|planes_of|surfaces_of|wall_contact|dem_mesh_hits|wear_closest_point_triangle|hist_seek|dem_hist_push_r|dem_hist_reserve|dem_forces|dem_forces_team|hit_before|dem_kick|dem_drift|dem_kick_range|dem_kick_drift_range|need_rebuild|__fmax|dem_pairs_build|dem_pairs_build_cells|maybe_pair|pairs_push|dem_pairs_carry)$/ }
    # the set-up and the final contact count of the bench (not part of a step)
    function setup(f) { return f ~ /(read_bed|coordination|strto|scanf|_IO_|round_and_return|str_to_mpn|mpn_|____strtod|__GI_|fgets|getc|main|memchr|strchr|wear_particles_add|_dl_|do_lookup|check_match)/ }
    $1 ~ /%$/ { p = $1 + 0; f = $3; sub(/\..*/, "", f); sub(/@plt$/, "", f); if ($2 == "[k]") f = "kernel"; if (setup(f)) next; tot += p; if (par(f)) pp += p; else { sp += p; ser[f] += p } }
    END {
      s = sp / tot;
      printf "%-4s threads 1: parallel part %.1f %%, serial part %.1f %% of the step; Amdahl 2-thread bound %.2f\n", sc, 100 * pp / tot, 100 * s, 1 / (s + (1 - s) / 2);
      n = 0; for (f in ser) { n++; name[n] = f }
      for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (ser[name[j]] > ser[name[i]]) { t = name[i]; name[i] = name[j]; name[j] = t }
      printf "     serial, largest first (%% of the step):";
      for (i = 1; i <= n && i <= 8; i++) printf " %s %.1f", name[i], 100 * ser[name[i]] / tot;
      printf "\n"
    }'
done
