#!/usr/bin/env bash
# plugin_symbols.sh DIR...: every plugin (libpoiplan_*.so) in the folders exports its entry point
# poiplan_plugin_manifest and nothing else (nm -D --defined-only), so that no two plugins, nor a
# plugin and the host, can bind each other's symbols (issue 25).
set -u
status=0; count=0
for dir in "$@"; do
  for so in "$dir"/libpoiplan_*.so; do
    [ -e "$so" ] || continue
    count=$((count + 1))
    syms=$(nm -D --defined-only "$so" | awk '{ print $NF }')
    others=$(grep -vx "poiplan_plugin_manifest" <<<"$syms" | grep . || true)
    n=$(grep -c . <<<"$syms")
    if [ -n "$others" ]; then
      echo "FAIL: $(basename "$so") exports $n symbols, not only poiplan_plugin_manifest; the first:"
      head -5 <<<"$others" | c++filt
      status=1
    elif [ -n "$(grep -x poiplan_plugin_manifest <<<"$syms")" ]; then
      echo "ok: $(basename "$so") exports poiplan_plugin_manifest only"
    else
      # The test library without an entry point (test_no_entry) exports nothing.
      echo "ok: $(basename "$so") exports nothing"
    fi
  done
done
[ "$count" -gt 0 ] || { echo "FAIL: no plugins in $*"; exit 1; }
[ "$status" = 0 ] && echo "PASS: $count plugins"
exit $status
