#!/usr/bin/env bash
# The long flight's short form (issue 14): 60 m of configs/fly/forest_strip_200m.yaml with
# its rolling map. Checks that the flight reached its goal without a collision, that the
# map held its 16 m window only (not the 210 m strip), that the window moved along, and that
# the map's memory stayed flat over the flight.
#   fly_rolling.sh POIPLAN CONFIG OUT_DIR [extra fly arguments]
set -euo pipefail
exe=$1 config=$2 out=$3; shift 3
"$exe" fly "$config" --set 'query.start=[-30,0,1.5]' --set 'query.goal=[30,0,1.5]' --out "$out" "$@"
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
failures = []
def expect(ok, what):
    if not ok:
        failures.append(what)
expect(s["status"] == "reached_goal", f"status {s['status']}")
expect(s["collisions"] == 0, f"{s['collisions']} collisions")
m = s["map"]
window = [b - a for a, b in zip(m["bounds_min"], m["bounds_max"])]
expect(abs(window[0] - 16.0) < 1e-6 and abs(window[1] - 16.0) < 1e-6, f"window {window}")
expect(m["voxels"] == 160 * 160 * 50, f"{m['voxels']} voxels, not the window's 1,280,000")
expect(m["window_moves"] >= 10, f"the window moved {m['window_moves']} times over 60 m")
mem = s["map_update_stages"]["memory_mb"]
expect(mem["max"] <= 1.05 * mem["median"], f"memory peaked at {mem['max']:.2f} MB, median {mem['median']:.2f} MB")
if failures:
    print("rolling flight FAILED: " + "; ".join(failures))
    sys.exit(1)
print(f"rolling flight OK: {m['window_moves']} window moves, "
      f"memory median {mem['median']:.2f} MB, max {mem['max']:.2f} MB")
PY
