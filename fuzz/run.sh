#!/usr/bin/env bash
# Run every fuzz target for a while: the libFuzzer ones from a build made with -Dfuzz=true
# (clang), starting from the seed corpora in fuzz/corpus/<target>/ (copied, so the committed
# seeds stay as they are).  Usage: fuzz/run.sh BUILD_DIR SECONDS
set -euo pipefail
build=$1
seconds=${2:-20}
top=$(cd "$(dirname "$0")/.." && pwd)
status=0
for exe in "$build"/fuzz/fuzz_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  target=${name#fuzz_}
  work=$(mktemp -d)
  [ -d "$top/fuzz/corpus/$target" ] && cp -r "$top/fuzz/corpus/$target/." "$work/"
  echo "fuzz: $name for ${seconds}s"
  if ! (cd "$work" && "$exe" -max_total_time="$seconds" -print_final_stats=1 -max_len=65536 \
        "$work" 2>&1 | tail -n 12); then
    echo "fuzz: $name FOUND A CRASH (artifacts in $work)"; status=1; continue
  fi
  rm -rf "$work"
done
exit $status
