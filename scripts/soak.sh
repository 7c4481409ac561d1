#!/usr/bin/env bash
# Soak (issue 26; not in CI): does anything grow over a long run?
#   scripts/soak.sh [FLY_LEGS] [NODE_LEGS] [BUILD_DIR]      (defaults 20, 60, build)
# 1. FLY_LEGS legs of `poiplan fly` on the 200 m strip (configs/fly/forest_strip_200m.yaml,
#    rolling map), alternately east and west, each leg its own process. Per leg: the resident
#    memory (VmRSS, sampled every second) in its first and last tenth and at its peak, the map's
#    memory (summary.json), the map's per-frame CPU cost (flight.csv's map_cpu_ms, mean) in the
#    first and last tenth of the frames; over the legs, the first and last leg's peaks.
# 2. poiplan_node on tests/ros/ros_forest.yaml with its test driver (a private rosmaster, as
#    tests/ros/run.sh) flying NODE_LEGS forest legs (about 10 s each) at 30 Hz frames; odometry
#    goes with every frame and at the driver's 50 Hz: the node's VmRSS every second, first vs
#    last tenth and peak.
# Prints one table per part; "growth" is last tenth over first tenth. The issue's target: within
# 5 % (a flat line), with no queue growing. FLY_LEGS=0 or NODE_LEGS=0 skips that part.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fly_legs=${1:-20}
node_legs=${2:-60}
build=${3:-$root/build}
poiplan=$build/bin/poiplan
work=$(mktemp -d)
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
[ -x "$poiplan" ] || { echo "soak: no $poiplan; build first (scripts/setup.sh)"; exit 2; }
echo "soak: $(date -u +%FT%TZ), $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"

# Samples VmRSS [kB] of PID into FILE every second until it exits.
sample_rss() {
  local pid=$1 file=$2
  while kill -0 "$pid" 2>/dev/null; do
    awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null >>"$file"
    sleep 1
  done
}
# "first_tenth_mean last_tenth_mean max" of a one-number-a-line file.
tenths() {
  awk '{v[NR] = $1} END {
    if (NR == 0) { print "- - -"; exit }
    n = int(NR / 10); if (n < 1) n = 1
    for (i = 1; i <= n; i++) { a += v[i]; b += v[NR - n + i] }
    m = v[1]; for (i = 1; i <= NR; i++) if (v[i] > m) m = v[i]
    printf "%.1f %.1f %.1f\n", a / n, b / n, m }' "$1"
}

# The mean of each tenth of a one-number-a-line file, in MB (kB in): the curve, not two points.
deciles() {
  awk '{v[NR] = $1} END {
    n = int(NR / 10); if (n < 1) exit
    for (d = 0; d < 10; d++) { s = 0; for (i = 1; i <= n; i++) s += v[d * n + i]; printf "%s%.1f", d ? " " : "", s / n / 1024 }
    printf "\n" }' "$1"
}

if [ "$fly_legs" -gt 0 ]; then
  echo "--- poiplan fly: $fly_legs legs of the 200 m strip"
  printf '%-4s %-6s %8s %9s %9s %9s %7s %9s %9s %9s %7s %8s\n' leg dir wall_s rss0_MB rss1_MB rssmax_MB growth map_MB cpu0_ms cpu1_ms growth reached
  first_peak="" last_peak=""
  for leg in $(seq 1 "$fly_legs"); do
    if [ $((leg % 2)) = 1 ]; then dir=east; from="[-100,0,1.5]"; to="[100,0,1.5]"
    else dir=west; from="[100,0,1.5]"; to="[-100,0,1.5]"; fi
    out=$work/fly$leg
    start=$(date +%s)
    "$poiplan" fly "$root/configs/fly/forest_strip_200m.yaml" --out "$out" \
      --set query.start="$from" --set query.goal="$to" >"$work/fly$leg.log" 2>&1 &
    pid=$!
    sample_rss "$pid" "$work/rss$leg"
    wait "$pid"; code=$?
    wall=$(( $(date +%s) - start ))
    read -r r0 r1 rmax < <(tenths "$work/rss$leg")
    map_mb=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('%.1f' % j['map_update_stages']['memory_mb']['max'])" "$out/summary.json" 2>/dev/null || echo -)
    reached=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j.get('reached_goal', j.get('status', '?')))" "$out/summary.json" 2>/dev/null || echo "exit $code")
    awk -F, 'NR > 1 && $12 != "" {print $12}' "$out/flight.csv" >"$work/cpu$leg" 2>/dev/null
    read -r c0 c1 _ < <(tenths "$work/cpu$leg")
    printf '%-4s %-6s %8s %9.1f %9.1f %9.1f %6.1f%% %9s %9s %9s %6.1f%% %8s\n' "$leg" "$dir" "$wall" \
      "$(echo "$r0 / 1024" | bc -l)" "$(echo "$r1 / 1024" | bc -l)" "$(echo "$rmax / 1024" | bc -l)" \
      "$(echo "100 * ($r1 - $r0) / $r0" | bc -l)" "$map_mb" "$c0" "$c1" \
      "$(echo "100 * ($c1 - $c0) / $c0" | bc -l 2>/dev/null || echo 0)" "$reached"
    echo "     RSS by tenth [MB]: $(deciles "$work/rss$leg")"
    [ -z "$first_peak" ] && first_peak=$rmax
    last_peak=$rmax
  done
  echo "fly: peak RSS first leg $(echo "$first_peak / 1024" | bc -l | xargs printf '%.1f') MB, last leg $(echo "$last_peak / 1024" | bc -l | xargs printf '%.1f') MB"
fi

if [ "$node_legs" -gt 0 ]; then
  node=$build/bin/poiplan_node
  driver=$build/tests/ros/ros_test_driver
  [ -x "$driver" ] || driver=$(find "$build" -name ros_test_driver -type f -perm -u+x | head -1)
  if [ ! -x "$node" ] || [ -z "$driver" ] || ! command -v rosmaster >/dev/null; then
    echo "--- node: skipped (poiplan_node, ros_test_driver or rosmaster missing)"
    exit 0
  fi
  port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work/ros_home
  unset ROS_HOSTNAME ROS_NAMESPACE
  rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 300); do
    python3 -c 'import os, xmlrpc.client; xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getPid("/soak")' 2>/dev/null && break
    sleep 0.1
  done
  cfg=$root/tests/ros/ros_forest.yaml
  echo "--- poiplan_node: $node_legs forest legs at 30 Hz frames"
  "$node" __name:=poiplan_node _config:="$cfg" _overrides:="fly.rate=30" >"$work/node.log" 2>&1 &
  node_pid=$!
  pids+=($node_pid)
  sample_rss "$node_pid" "$work/node_rss" &
  pids+=($!)
  start=$(date +%s)
  "$driver" "$cfg" --forest-legs "$node_legs" --set fly.rate=30 >"$work/driver.log" 2>&1
  code=$?
  wall=$(( $(date +%s) - start ))
  kill "$node_pid" 2>/dev/null; wait "$node_pid" 2>/dev/null
  read -r r0 r1 rmax < <(tenths "$work/node_rss")
  printf 'node: %d s, driver exit %d; RSS first tenth %.1f MB, last tenth %.1f MB (growth %.1f%%), peak %.1f MB\n' \
    "$wall" "$code" "$(echo "$r0 / 1024" | bc -l)" "$(echo "$r1 / 1024" | bc -l)" \
    "$(echo "100 * ($r1 - $r0) / $r0" | bc -l)" "$(echo "$rmax / 1024" | bc -l)"
  echo "node RSS by tenth [MB]: $(deciles "$work/node_rss")"
  grep -E '^(forest|all|PASS|FAIL)' "$work/driver.log" | head -5
fi
