#!/usr/bin/env bash
# plan_outputs.sh POIPLAN CONFIG OUT [args...]: runs `poiplan plan` and checks
# the four outputs: trajectory.csv header and 0.01 s rows from start to goal,
# report.json keys, a non-trivial plan.png, and a config.yaml that `check` accepts.
set -euo pipefail
poiplan=$1; config=$2; out=$3; shift 3
rm -rf "$out"
"$poiplan" plan "$config" --out "$out" "$@"
for f in trajectory.csv report.json plan.png config.yaml; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f missing or empty"; exit 1; }
done
[ "$(head -1 "$out/trajectory.csv")" = "t,x,y,z,vx,vy,vz,ax,ay,az" ] || { echo "FAIL: csv header"; exit 1; }
awk -F, 'NR == 2 && $1 != "0.000000" { print "FAIL: first row t = " $1; exit 1 }
         NR > 2 { dt = $1 - prev; if (dt > 0.0100001 || dt <= 0) { print "FAIL: step " dt " at row " NR; exit 1 } }
         NR > 1 { prev = $1 }' "$out/trajectory.csv"
for key in '"status"' '"loops"' '"pois"' '"timing_ms"' '"metrics"' '"min_clearance"' '"accumulated_clearance"' '"plugins"' '"config"'; do
  grep -q "$key" "$out/report.json" || { echo "FAIL: report.json has no $key"; exit 1; }
done
grep -q '"status": "success"' "$out/report.json" || { echo "FAIL: status is not success"; exit 1; }
"$poiplan" check "$out/config.yaml" >/dev/null 2>&1 || { echo "FAIL: config.yaml does not load again"; exit 1; }
[ "$(stat -c %s "$out/plan.png")" -gt 20000 ] || { echo "FAIL: plan.png is suspiciously small"; exit 1; }
