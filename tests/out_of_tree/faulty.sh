#!/usr/bin/env bash
# faulty.sh BUILD_DIR: installs the build into a temporary prefix, builds the faulty plugins of
# tests/out_of_tree/faulty against it with find_package(poiplan), and runs the installed contract
# suites on them with ctest (poiplan_add_contract_tests). Each fault must fail its checks with
# one line that names the plugin and the rule it broke (issue 25):
# - sleepy_searcher sleeps 5 s and never polls its deadline: the deadline rules fail (no clock
#   decides it), and under a hang guard of 1 s (POIPLAN_CONTRACT_HANG_GUARD_S) a check fails
#   with "did not return";
# - throwing_searcher and throwing_optimizer throw an int: every check fails once, naming the
#   type, never with gtest's "Unknown C++ exception".
# The test names carry the plugin's name (contract.searcher.SearcherContract.<check>/<plugin>).
# POIPLAN_OOT_JOBS: build jobs (2).
set -euo pipefail
build=$1
src=$(cd "$(dirname "$0")" && pwd)/faulty
jobs=${POIPLAN_OOT_JOBS:-2}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j"$jobs" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
cd "$work/build"
fail() { echo "FAIL: $*"; exit 1; }

# expect_failing REGEX COUNT LINE...: the ctest checks REGEX selects are COUNT, all fail, and the
# output has exactly one line matching each LINE per check.
expect_failing() {
  local regex=$1 count=$2; shift 2
  local log=$work/ctest.$RANDOM.log
  if ctest -R "$regex" --output-on-failure >"$log" 2>&1; then cat "$log"; fail "ctest -R '$regex' passed"; fi
  local run; run=$(grep -Ec "Test +#[0-9]+: " "$log" || true)
  local failed; failed=$(grep -Ec "Test +#[0-9]+: .*\*\*\*(Failed|Exception)" "$log" || true)
  grep -E "Test +#[0-9]+: " "$log"
  [ "$run" = "$count" ] || { cat "$log"; fail "ctest -R '$regex' ran $run checks, expected $count"; }
  [ "$failed" = "$count" ] || { cat "$log"; fail "$failed of $count checks failed"; }
  for line in "$@"; do
    local n; n=$(grep -Ec -- "$line" "$log" || true)
    [ "$n" = "$count" ] || { cat "$log"; fail "$n lines match, expected $count: $line"; }
    grep -Em1 -- "$line" "$log"
  done
  if grep -q "Unknown C++ exception" "$log"; then cat "$log"; fail "gtest's 'Unknown C++ exception' in the output"; fi
}

no_throw='broke the rule "no exception escapes a call into the plugin \(report failure in the result\)"'
# The names: the plugin's own, no "Bundled/".
names=$(ctest -N)
grep -q "contract.searcher.SearcherContract.PollsItsDeadlineAndStopsWhenItHasExpired/sleepy_searcher$" <<<"$names" \
  || { echo "$names"; fail "the checks are not named after the plugin"; }
if grep -q Bundled <<<"$names"; then echo "$names"; fail "a check is named Bundled"; fi

expect_failing "PollsItsDeadline.*/sleepy_searcher" 1 \
  "searcher 'sleepy_searcher' broke the rule \"a searcher polls its deadline while it works\"" \
  "searcher 'sleepy_searcher' broke the rule \"a deadline that has expired ends the search with kBudgetExceeded\": given Deadline::expiredNow\(\) it returned success"
export POIPLAN_CONTRACT_HANG_GUARD_S=1
expect_failing "EmptyMapGivesAStraight.*/sleepy_searcher" 1 \
  "searcher 'sleepy_searcher' broke the rule \"a call into the plugin returns\": search\(\) did not return within 1 s"
unset POIPLAN_CONTRACT_HANG_GUARD_S
n=$(ctest -N -R "contract.searcher.*/throwing_searcher" | grep -Ec "Test +#" || true)
[ "$n" -ge 7 ] || fail "only $n searcher checks"
expect_failing "contract.searcher.*/throwing_searcher" "$n" \
  "searcher 'throwing_searcher' $no_throw: search\(\) threw a non-standard exception \(int\), not derived from std::exception"
n=$(ctest -N -R "contract.optimizer.*/throwing_optimizer" | grep -Ec "Test +#" || true)
[ "$n" -ge 6 ] || fail "only $n optimizer checks"
expect_failing "contract.optimizer.*/throwing_optimizer" "$n" \
  "optimizer 'throwing_optimizer' $no_throw: optimize\(\) threw a non-standard exception \(int\), not derived from std::exception"
echo PASS
