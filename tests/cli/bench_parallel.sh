#!/usr/bin/env bash
# bench_parallel.sh POIPLAN OUT_DIR ARGS...   (ARGS: global options, "bench", its arguments)
# docs/performance.md's scale-out with GNU parallel: the bench split into 3 shards run by
# `parallel`, joined with --merge, gives the same trials.csv (times aside) as one whole run.
# Exit 77 (ctest SKIP) when GNU parallel is not installed.
set -euo pipefail
exe=$1; out=$2; shift 2
command -v parallel >/dev/null || { echo "SKIP: GNU parallel is not installed (apt-get install parallel)"; exit 77; }
rm -rf "$out"; mkdir -p "$out"
"$exe" "$@" --quiet --out "$out/whole"
# -q: the arguments reach poiplan as they are (no shell globbing of [8,8,3]).
parallel --will-cite -q --halt now,fail=1 -j 2 "$exe" "$@" --shard {}/3 --quiet --out "$out/shard{}" ::: 1 2 3
"$exe" bench --merge "$out"/shard1 "$out"/shard2 "$out"/shard3 --out "$out/merged"
# shellcheck source=bench_strip.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_strip.sh"
if ! diff <(bench_strip "$out/whole/trials.csv") <(bench_strip "$out/merged/trials.csv") >"$out/merged.diff"; then
  echo "FAIL: merged shards differ from the whole run:"; head -20 "$out/merged.diff"; exit 1
fi
rows=$(($(wc -l <"$out/whole/trials.csv") - 1))
[ "$rows" -gt 0 ] || { echo "FAIL: no rows"; exit 1; }
echo "PASS: $rows rows equal for 3 shards run by GNU parallel and merged, and the whole run"
