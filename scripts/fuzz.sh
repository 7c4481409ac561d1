#!/usr/bin/env bash
# libFuzzer over every fuzz target of tests/fuzz (docs/testing.md "Fuzzing and hostile input").
#   scripts/fuzz.sh [SECONDS] [TARGET...]        (default 60 s each, every target)
# Installs Debian 12's clang-16, libfuzzer-16-dev and libclang-rt-16-dev (the sanitizer and
# fuzzer runtimes) when missing (only here, not in setup.sh),
# builds build-fuzz with -DPOIPLAN_FUZZ=ON (ASan, UBSan, coverage), then runs each target for
# SECONDS over a working copy of its seed corpus (build-fuzz/fuzz-work/<target>; new inputs
# libFuzzer finds stay there), with its dictionary, 1 s per input (slower is a finding: a
# timeout) and 2 GB of memory. Findings go to build-fuzz/fuzz-artifacts/<target>/ (crash-*,
# timeout-*, oom-*); replay one with build-fuzz/bin/fuzz_<target> FILE. Prints one line per
# target (seconds, executions, findings) and exits 1 when there was any.
# Environment: POIPLAN_FUZZ_JOBS (build jobs, default nproc), CC/CXX (default clang-16).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
seconds=${1:-60}
shift || true
build=$POIPLAN_ROOT/build-fuzz
jobs=${POIPLAN_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}

cc=${CC:-clang-16}
cxx=${CXX:-clang++-16}
if ! command -v "$cxx" >/dev/null || ! ls /usr/lib/llvm-16/lib/clang/16/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  if [ "$cxx" = clang++-16 ]; then
    POIPLAN_PACKAGES=(clang-16 libfuzzer-16-dev libclang-rt-16-dev)
    poiplan_install_packages
  fi
fi
command -v "$cxx" >/dev/null || { echo "poiplan: $cxx not found; install clang-16 libfuzzer-16-dev or set CXX" >&2; exit 2; }

CC=$cc CXX=$cxx cmake -S "$POIPLAN_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="-O1 -g" -DCMAKE_C_FLAGS="-O1 -g" -DPOIPLAN_FUZZ=ON \
  -DPOIPLAN_BUILD_BENCHMARKS=OFF >/dev/null
all=$(sed -n 's/^poiplan_fuzz_target(\([a-z_]*\).*/\1/p' "$POIPLAN_ROOT/tests/fuzz/CMakeLists.txt")
targets=${*:-$all}
build_targets=()
for t in $targets; do build_targets+=("fuzz_$t"); done
cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
status=0
for t in $targets; do
  work=$build/fuzz-work/$t
  artifacts=$build/fuzz-artifacts/$t
  mkdir -p "$work" "$artifacts"
  cp -n "$POIPLAN_ROOT/tests/fuzz/corpus/$t"/* "$work"/ 2>/dev/null || true
  dict=()
  d=$(sed -n "s/^poiplan_fuzz_target($t .*DICT \([a-z_.]*\).*/\1/p" "$POIPLAN_ROOT/tests/fuzz/CMakeLists.txt")
  [ -n "$d" ] && dict=(-dict="$POIPLAN_ROOT/tests/fuzz/$d")
  before=$(ls "$artifacts" | wc -l)
  log=$build/fuzz-artifacts/$t.log
  start=$(date +%s)
  # -fork: a finding does not end the run; each one is kept in $artifacts.
  "$build/bin/fuzz_$t" "$work" "${dict[@]}" -max_total_time="$seconds" -timeout=1 \
    -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    >"$log" 2>&1 || true
  end=$(date +%s)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s+=$2} END {print s+0}' || true)
  [ "$execs" = 0 ] && execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
  found=$(( $(ls "$artifacts" | wc -l) - before ))
  corpus=$(ls "$work" | wc -l)
  printf 'fuzz %-16s %5d s  %10s executions  corpus %5d  findings %d%s\n' "$t" $((end - start)) \
    "${execs:-?}" "$corpus" "$found" "$([ "$found" -gt 0 ] && echo " (see $artifacts, $log)")"
  [ "$found" -gt 0 ] && status=1
done
exit $status
