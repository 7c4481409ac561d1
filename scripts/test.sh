#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs ctest, then
# builds once more with -fsanitize=address,undefined and runs the suite again.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
poiplan_install_packages
poiplan_build "$POIPLAN_ROOT/build"
(cd "$POIPLAN_ROOT/build" && ctest -j "$jobs" --output-on-failure)
if [ "${POIPLAN_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "poiplan: sanitizer build (address, undefined)" >&2
  poiplan_build_sanitized "$POIPLAN_ROOT/build-asan"
  # The install test rebuilds a plugin outside the tree, and the browser test drives Chromium on
  # pages the plain build wrote the same way: once, in the plain build, is enough.
  # use_tls=0: LeakSanitizer's tracer crashed (signal 11) scanning thread-local storage at the
  # exit of map_contract_test's heuristic_map cases under ctest (2026-12-21, not understood yet,
  # see the issue-25 note). Not scanning TLS can only add leak reports (objects held only by a
  # thread_local look leaked), never hide one; tests/lsan.supp names the one such report
  # (glibc's per-thread dlerror buffer).
  (cd "$POIPLAN_ROOT/build-asan" && ASAN_OPTIONS=detect_leaks=1 \
     LSAN_OPTIONS="use_tls=0:suppressions=$POIPLAN_ROOT/tests/lsan.supp" \
     ctest -j "$jobs" --output-on-failure -E '^(install|browser)\.')
fi
