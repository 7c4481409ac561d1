#!/usr/bin/env bash
# structure_queries.sh POIPLAN OUT_DIR CONFIGS_DIR
# The short form of issue 24's 3-D queries (docs/searchers.md "3-D structure"): every searcher
# (hybrid A*, A*, JPS, OMPL's RRT-Connect) on random connected queries in a small hall (walls
# with windows between a floor and a ceiling) and a small canopy (trunks with level branches),
# untimed (node, iteration and loop counts end the work, so no verdict depends on the machine).
# Every trial must plan, be collision-free against the scene's true obstacles and within the
# vehicle's limits.
set -euo pipefail
exe=$1; out=$2; cfg=$3
rm -rf "$out"; mkdir -p "$out"
untimed=(--set planner.time_budget_ms=0 --set searcher.params.time_budget_ms=0)
fail=0
for scene in "hall:[16,12,5]" "canopy:[14,14,5]"; do
  kind=${scene%%:*}; size=${scene#*:}
  "$exe" bench "$cfg/default.yaml" "$cfg/heuristic_astar.yaml" "$cfg/heuristic_jps.yaml" \
    "$cfg/heuristic_ompl.yaml" --set scene.generator="$kind" --set scene.size="$size" \
    --set query.random_pairs=4 --set query.distance=8 "${untimed[@]}" --vary query --trials 4 \
    --quiet --out "$out/$kind" >"$out/$kind.log" 2>&1 || { echo "FAIL: bench in $kind"; cat "$out/$kind.log"; exit 1; }
  python3 - "$out/$kind/trials.csv" "$kind" <<'PY' || fail=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
bad = [r for r in rows if r["status"] != "success" or r["collision_free"] != "1" or r["dynamics_ok"] != "1"]
for r in bad:
    print(f"FAIL: {sys.argv[2]} {r['config']} trial {r['trial']}: {r['status']} {r['message']} "
          f"collision_free={r['collision_free']} dynamics_ok={r['dynamics_ok']}")
configs = sorted({r["config"] for r in rows})
if len(rows) != 4 * 4 or len(configs) != 4:
    print(f"FAIL: {sys.argv[2]}: {len(rows)} rows of {len(configs)} configurations, expected 16 of 4")
    sys.exit(1)
print(f"{sys.argv[2]}: {len(rows) - len(bad)}/{len(rows)} planned and safe ({', '.join(configs)})")
sys.exit(1 if bad else 0)
PY
done
[ "$fail" = 0 ] && echo "PASS: every searcher plans every 3-D query safely"
exit $fail
