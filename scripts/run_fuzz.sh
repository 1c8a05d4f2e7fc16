#!/usr/bin/env bash
# Runs every libFuzzer target of BUILD_DIR/bin (built with -DAOM_FUZZ=ON) for
# SECONDS each, on its seed corpus tests/fuzz/corpus/<target>, and prints per
# target: executions, seconds, crashes (crash-, leak-, timeout- and oom- files).
# New inputs go to BUILD_DIR/fuzz/<target>/corpus, findings to
# BUILD_DIR/fuzz/<target>/; the seed corpora in the repo are only read.
# Usage: scripts/run_fuzz.sh BUILD_DIR SECONDS [TARGET...]
set -u
build=${1:?build folder}
seconds=${2:?seconds per target}
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$build"/bin/fuzz_*; do targets+=("$(basename "$exe")"); done
fi
status=0
rows=()
for target in "${targets[@]}"; do
  name=${target#fuzz_}
  out="$build/fuzz/$target"
  mkdir -p "$out/corpus"
  log="$out/log.txt"
  echo "== $target: ${seconds} s (log: $log)"
  # -timeout 10: an input that takes 10 s is a hang; -rss_limit_mb 2048: libFuzzer's default, said.
  started=$(date +%s)
  "$build/bin/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/" "$out/corpus" "$root/tests/fuzz/corpus/$name" >"$log" 2>&1
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  [ -n "$secs" ] || secs=$(( $(date +%s) - started ))  # stopped by a finding: no "Done" line, the wall time
  crashes=$(find "$out" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  [ "$crashes" -eq 0 ] || status=1
  rows+=("$(printf '%-20s %12s %8s %8s' "$target" "${runs:-?}" "${secs:-?}" "$crashes")")
done
printf '%-20s %12s %8s %8s\n' target executions seconds crashes
printf '%s\n' "${rows[@]}"
exit $status
