#!/usr/bin/env bash
# Runs the whole test suite on a machine kept busy on purpose, to show that no verdict
# depends on how fast the machine is (docs/testing.md, "Tests on a busy machine").
#
#   scripts/stress-tests.sh [--rounds N] [--burners B] [--jobs J] [--release-only]
#
# Builds what scripts/test.sh builds (Release in build/, address+undefined sanitizers in
# build-asan/), then, N times in a row (default 3), runs ctest in each build with J parallel
# tests (default twice the cores) while B busy loops (default one per core) compete for the
# CPU. The burners are started and stopped by this script (also on Ctrl-C). Prints the wall
# time of every run and ends with "N passed, N failed" over the runs; exit 1 when any failed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

cores=$(nproc 2>/dev/null || echo 2)
rounds=3 burners=$cores jobs=$((2 * cores)) release_only=0
while [ $# -gt 0 ]; do
  case $1 in
    --rounds) rounds=$2; shift ;;
    --burners) burners=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --release-only) release_only=1 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "stress-tests.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for v in rounds burners jobs; do
  [[ ${!v} =~ ^[0-9]+$ ]] || { echo "stress-tests.sh: --$v '${!v}' is not a whole number" >&2; exit 2; }
done

poiplan_install_packages
poiplan_build "$POIPLAN_ROOT/build"
builds=("$POIPLAN_ROOT/build")
if [ $release_only = 0 ]; then
  poiplan_build_sanitized "$POIPLAN_ROOT/build-asan"
  builds+=("$POIPLAN_ROOT/build-asan")
fi

pids=()
stop_burners() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait "${pids[@]}" 2>/dev/null || true
  pids=()
}
trap stop_burners EXIT INT TERM
for _ in $(seq "$burners"); do
  ( while :; do :; done ) &
  pids+=($!)
done
echo "stress-tests: $burners busy loop(s) on $cores core(s), ctest -j $jobs, $rounds round(s)" >&2

passed=0 failed=0
log_dir=$(mktemp -d)
for round in $(seq "$rounds"); do
  for b in "${builds[@]}"; do
    name=$(basename "$b")
    log="$log_dir/round${round}_$name.log"
    start=$(date +%s)
    status=ok
    extra=()
    # The install test rebuilds a plugin outside the tree; the plain build covers it.
    [ "$name" = build-asan ] && extra=(-E '^install\.')
    if ! (cd "$b" && ASAN_OPTIONS=detect_leaks=1 ctest -j "$jobs" --output-on-failure "${extra[@]}") \
        >"$log" 2>&1; then
      status=FAILED
    fi
    end=$(date +%s)
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    summary=$(grep -E 'tests passed|tests failed' "$log" | tail -1)
    echo "round $round, $name: $status in $((end - start)) s (load average $load): $summary"
    if [ $status = ok ]; then
      passed=$((passed + 1))
    else
      failed=$((failed + 1))
      grep -E '^\s*[0-9]+ - ' "$log" | sed 's/^/    /' || true
      echo "    log: $log"
    fi
  done
done
stop_burners
echo "stress-tests: $passed passed, $failed failed"
[ $failed = 0 ]
