#!/usr/bin/env bash
# fly_outputs.sh POIPLAN CONFIG OUT [args...]: runs `poiplan fly` and checks its
# four outputs: flight.csv (header, 0.01 s rows from t = 0, ends at the goal),
# summary.json keys and verdict, a non-trivial flight.png, and a config.yaml
# that `check` accepts.
set -euo pipefail
poiplan=$1; config=$2; out=$3; shift 3
rm -rf "$out"
"$poiplan" fly "$config" --out "$out" "$@"
for f in flight.csv summary.json flight.png config.yaml; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f missing or empty"; exit 1; }
done
head -1 "$out/flight.csv" | grep -q '^t,x,y,z,vx,vy,vz,replans,plan_ms,map_ms' ||
  { echo "FAIL: flight.csv header: $(head -1 "$out/flight.csv")"; exit 1; }
awk -F, 'NR == 2 && $1 != "0.000000" { print "FAIL: first row t = " $1; exit 1 }
         NR > 2 { dt = $1 - prev; if (dt > 0.0100001 || dt < 0.0099999) { print "FAIL: step " dt " at row " NR; exit 1 } }
         NR > 1 { prev = $1; if ($9 != "") plans++; if ($10 != "") frames++ }
         END { if (plans < 2 || frames < 10) { print "FAIL: " plans " replans, " frames " frames logged"; exit 1 } }' "$out/flight.csv"
for key in '"success": true' '"flight_time"' '"path_length"' '"min_clearance"' '"replans"' \
           '"planning_ms"' '"map_update_ms"' '"mean"' '"max"' '"p90"' '"collisions": 0' '"config"' '"fly"' \
           '"replan_stages"' '"search"' '"optimize"' '"poi"' '"safety"' '"local_goal"' '"cpu_ms"' '"wall_ms"'; do
  grep -q "$key" "$out/summary.json" || { echo "FAIL: summary.json has no $key"; exit 1; }
done
"$poiplan" check "$out/config.yaml" >/dev/null 2>&1 || { echo "FAIL: config.yaml does not load again"; exit 1; }
[ "$(stat -c %s "$out/flight.png")" -gt 20000 ] || { echo "FAIL: flight.png is suspiciously small"; exit 1; }
echo "flight outputs OK"
