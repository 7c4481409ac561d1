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
  # intercept_tls_get_addr=0: GCC 12's sanitizer runtime (up to GCC 13 and LLVM 16) takes a
  # dynamic TLS block whose address is 16 mod 4096 for a pre-2.25 glibc block with a header, reads
  # a bogus range from the two words before it, and LeakSanitizer's tracer dies scanning it
  # ("Tracer caught signal 11" at exit; google/sanitizers#1322). A plugin's thread_local (the
  # brick index's scratch list) is such a block; where malloc puts it depends on what the
  # process allocated before (it crashed under ctest, never from a shell). Without the
  # interceptor the blocks are plain heap chunks that glibc's DTV points to, and the DTV is
  # reached from the thread's static TLS, which LeakSanitizer still scans: nothing is hidden
  # and nothing extra is reported.
  (cd "$POIPLAN_ROOT/build-asan" && ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0 \
     ctest -j "$jobs" --output-on-failure -E '^(install|browser)\.')
fi
