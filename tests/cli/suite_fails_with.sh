#!/usr/bin/env bash
# suite_fails_with.sh SUITE FILTER PATTERN... [--not PATTERN] [--once PATTERN]
# Runs the contract SUITE (a gtest binary; the plugin and its parameters come from the
# POIPLAN_CONTRACT_* environment) on the tests FILTER selects. Passes when it fails (exit 1),
# its output matches every PATTERN (extended regular expressions), matches no --not PATTERN,
# and has exactly one line matching each --once PATTERN.
set -u
suite=$1; filter=$2; shift 2
out=$("$suite" --gtest_filter="$filter" 2>&1); code=$?
echo "$out"
if [ "$code" != 1 ]; then echo "FAIL: the suite exited $code, expected 1 (a failed check)"; exit 1; fi
while [ $# -gt 0 ]; do
  if [ "$1" = "--not" ]; then
    if grep -Eq -- "$2" <<<"$out"; then echo "FAIL: the output matches: $2"; exit 1; fi
    shift 2
  elif [ "$1" = "--once" ]; then
    n=$(grep -Ec -- "$2" <<<"$out" || true)
    if [ "$n" != 1 ]; then echo "FAIL: $n lines match, expected one: $2"; exit 1; fi
    shift 2
  else
    if ! grep -Eq -- "$1" <<<"$out"; then echo "FAIL: the output does not match: $1"; exit 1; fi
    shift
  fi
done
echo PASS
