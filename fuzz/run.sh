#!/usr/bin/env bash
# Run every fuzz target for a while: the libFuzzer ones from a build made with -Dfuzz=true
# (clang), starting from the seed corpora in fuzz/corpus/<target>/ (copied, so the committed
# seeds stay as they are).  The random seed is fixed (WEAR_FUZZ_SEED, default 1) so CI repeats
# the same exploration; set another to explore further.  Usage: fuzz/run.sh BUILD_DIR SECONDS
set -euo pipefail
build=$(cd "$1" && pwd)
seconds=${2:-20}
top=$(cd "$(dirname "$0")/.." && pwd)
status=0
for exe in "$build"/fuzz/fuzz_*; do
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  name=$(basename "$exe")
  target=${name#fuzz_}
  work=$(mktemp -d)
  [ -d "$top/fuzz/corpus/$target" ] && cp -r "$top/fuzz/corpus/$target/." "$work/"
  echo "fuzz: $name for ${seconds}s"
  # -rss_limit_mb: HDF5 may allocate what a corrupt header claims; a clean refusal is fine, an
  # allocation past the limit is reported as a finding
  if ! (cd "$work" && "$exe" -max_total_time="$seconds" -print_final_stats=1 -max_len=65536 \
        -rss_limit_mb=2048 -timeout=10 -seed="${WEAR_FUZZ_SEED:-1}" "$work" > fuzz.log 2>&1); then
    tail -n 30 "$work/fuzz.log"
    echo "fuzz: $name FOUND A CRASH (artifacts in $work)"; status=1; continue
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$work/fuzz.log" | tr '\n' ' '; echo
  rm -rf "$work"
done
exit $status
