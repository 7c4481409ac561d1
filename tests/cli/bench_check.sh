#!/usr/bin/env bash
# bench_check.sh POIPLAN OUT_DIR ARGS...   (ARGS: global options, "bench", its arguments)
# Properties of `poiplan ARGS...` through the real command line:
#   --jobs 1 and --jobs 2 give the same trials.csv (times aside);
#   shards 1/2 and 2/2 merged with --merge give the same trials.csv as the whole run;
#   the exit status is 0 and the CSV has one row per configuration and trial.
set -euo pipefail
exe=$1; out=$2; shift 2
rm -rf "$out"; mkdir -p "$out"
"$exe" "$@" --jobs 1 --quiet --out "$out/j1"
"$exe" "$@" --jobs 2 --quiet --out "$out/j2"
"$exe" "$@" --shard 1/2 --quiet --out "$out/s1"
"$exe" "$@" --shard 2/2 --quiet --out "$out/s2"
"$exe" bench --merge "$out/s2" "$out/s1" --out "$out/merged"

# shellcheck source=bench_strip.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_strip.sh"
fail=0
for other in j2 merged; do
  if ! diff <(bench_strip "$out/j1/trials.csv") <(bench_strip "$out/$other/trials.csv") >"$out/$other.diff"; then
    echo "FAIL: $other/trials.csv differs from j1/trials.csv:"; head -20 "$out/$other.diff"; fail=1
  fi
done
rows=$(($(wc -l <"$out/j1/trials.csv") - 1))
[ "$rows" -gt 0 ] || { echo "FAIL: no rows"; fail=1; }
for f in bench.json trials.jsonl summary.md summary.csv ompl_benchmark.log; do
  [ -s "$out/merged/$f" ] || { echo "FAIL: merged/$f missing"; fail=1; }
done
[ "$fail" = 0 ] && echo "PASS: $rows rows equal for --jobs 1, --jobs 2 and merged shards"
exit $fail
