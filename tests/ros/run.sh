#!/usr/bin/env bash
# The ROS integration test (docs/ros.md, "The test"):
#   run.sh NODE DRIVER CONFIG POIPLAN ROS_PACKAGE_DIR
# checks that roslaunch finds the node through the launch file (when roslaunch is installed),
# starts a private ROS master on a free port, then
#   1. a bad configuration (an override with a misspelled key, and a file naming a missing
#      plugin): the node must exit with status 2 and the one-line error `poiplan check` prints;
#   2. poiplan_node on CONFIG and ros_test_driver, which plays a quadrotor (sim::QuadrotorModel)
#      with a depth camera in CONFIG's scene plus a pillar, sends a goal behind it, and checks
#      the published trajectories against the scene's ground truth, the setpoints' yaw rate and
#      the flown path (ros_test_driver.cpp);
#   3. a start facing away from the goal (issue 22's yaw step), flown to the goal, and clouds
#      and odometry in a frame TF does not know, which the node must refuse;
#   4. legs through a medium forest (ros_forest.yaml; POIPLAN_ROS_FOREST_LEGS=N of them, 2 by
#      default, about 11 s each; 10 is issue 22's target, 0 skips), judged on reached,
#      collisions, workspace and yaw rate; the rest of its table is measurements.
# The master and the node are stopped on every exit. Exit 77 (SKIP) without rosmaster.
set -u
node=$1 driver=$2 config=$3 poiplan=$4 package_dir=$5
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
command -v rosmaster >/dev/null || { echo "SKIP: rosmaster not found (Debian: apt-get install python3-rosmaster)"; exit 77; }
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

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work/ros_home
unset ROS_HOSTNAME ROS_NAMESPACE
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 1 300); do
  if python3 -c 'import os, xmlrpc.client; xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getPid("/run.sh")' 2>/dev/null; then up=1; break; fi
  sleep 0.1
done
[ $up = 1 ] || { echo "FAIL: the ROS master on port $port did not answer in 30 s"; cat "$work/master.log"; exit 1; }
echo "master at $ROS_MASTER_URI"
status=0

# 0. The launch file starts this node (roslaunch --args prints its command line; no master).
if command -v roslaunch >/dev/null; then
  line=$(ROS_PACKAGE_PATH=$(dirname "$package_dir") roslaunch --args poiplan_node poiplan poiplan.launch 2>&1)
  if [[ "$line" == *"$package_dir/poiplan_node "*"__name:=poiplan_node"* ]]; then
    echo "ok (launch file): $line"
  else
    echo "FAIL (launch file): roslaunch --args poiplan_node poiplan poiplan.launch printed: $line"; status=1
  fi
  # Its arguments reach the node's parameters: z_min and z_max as ~overrides after the
  # overrides argument's, the rates as they are.
  params=$(ROS_PACKAGE_PATH=$(dirname "$package_dir") roslaunch --dump-params poiplan poiplan.launch \
    overrides:="fly.horizon=7" z_min:=0.4 z_max:=2.6 setpoint_rate:=40 status_rate:=5 2>&1)
  want_overrides="/poiplan_node/overrides: fly.horizon=7;planner.z_min=0.4;planner.z_max=2.6"
  if [[ "$params" == *"$want_overrides"* && "$params" == *"/poiplan_node/setpoint_rate: 40"* &&
        "$params" == *"/poiplan_node/status_rate: 5"* ]]; then
    echo "ok (launch arguments): z_min, z_max -> ~overrides; setpoint_rate, status_rate"
  else
    echo "FAIL (launch arguments): roslaunch --dump-params printed: $params"; status=1
  fi
  params=$(ROS_PACKAGE_PATH=$(dirname "$package_dir") roslaunch --dump-params poiplan poiplan.launch 2>&1)
  if [[ "$params" == *"/poiplan_node/overrides: ''"* ]]; then
    echo "ok (launch arguments): no z_min, z_max: no overrides"
  else
    echo "FAIL (launch arguments): without arguments roslaunch --dump-params printed: $params"; status=1
  fi
else
  echo "launch file not checked: roslaunch not installed (Debian: python3-roslaunch)"
fi

# 0b. The package.xml is a format-2 catkin manifest that catkin_pkg (what catkin and rospack's
#     tools parse manifests with) accepts without errors or warnings.
if /usr/bin/python3 -c 'import catkin_pkg' 2>/dev/null; then
  if out=$(/usr/bin/python3 - "$package_dir/package.xml" 2>&1 <<'PY'
import sys
from catkin_pkg.package import parse_package
warnings = []
pkg = parse_package(sys.argv[1], warnings=warnings)
pkg.validate(warnings=warnings)
assert pkg.package_format == 2, "format %d, want 2" % pkg.package_format
assert [d.name for d in pkg.buildtool_depends] == ["catkin"], "buildtool_depend: %s" % pkg.buildtool_depends
assert pkg.exec_depends, "no exec (run) dependencies"
assert not warnings, "warnings: %s" % warnings
print("%s %s, format %d, maintainer %s, %d exec depends" % (pkg.name, pkg.version, pkg.package_format, pkg.maintainers[0].email, len(pkg.exec_depends)))
PY
  ); then
    echo "ok (package.xml): $out"
  else
    echo "FAIL (package.xml): $package_dir/package.xml: $out"; status=1
  fi
else
  echo "package.xml not checked: catkin_pkg not installed (Debian: python3-catkin-pkg)"
fi

# 1. Bad configurations: status 2 and the CLI's line.
expect_cli_error() {  # NAME NODE_ARGS... -- CLI_ARGS...
  local name=$1; shift
  local node_args=() cli_args=()
  while [ "$1" != "--" ]; do node_args+=("$1"); shift; done; shift
  cli_args=("$@")
  local want got code
  want=$("$poiplan" check "${cli_args[@]}" 2>&1 >/dev/null | grep '^error: ')
  "$node" __name:="bad_$name" "${node_args[@]}" >"$work/$name.out" 2>"$work/$name.err"
  code=$?
  got=$(grep '^error: ' "$work/$name.err")
  if [ "$code" != 2 ] || [ -z "$want" ] || [ "$got" != "$want" ] || [ "$(grep -c '^error: ' "$work/$name.err")" != 1 ]; then
    echo "FAIL ($name): node exit $code (want 2)"; echo "  node: $got"; echo "  cli:  $want"; status=1
  else
    echo "ok ($name): exit 2, $got"
  fi
}
expect_cli_error misspelled_override _config:="$config" _overrides:="map.params.d_mapp=0.3" \
  -- "$config" --set map.params.d_mapp=0.3
expect_cli_error missing_plugin _config:="$here/../cli/misspelled.yaml" -- "$here/../cli/misspelled.yaml"
expect_cli_error missing_file _config:="$work/no_such.yaml" -- "$work/no_such.yaml"

# 2. A goal behind a pillar, then a new obstacle: with depth images (TF for the camera), with
#    world-frame point clouds (placed at the odometry's pose), and with depth images and no TF
#    (the camera's pose from the odometry), each with a fresh node.
fly_once() {  # NAME NODE_ARGS... -- DRIVER_ARGS...  (fly_config, driver_timeout: optional)
  local name=$1; shift
  local pass_config=${fly_config:-$config}
  local node_args=()
  while [ "$1" != "--" ]; do node_args+=("$1"); shift; done; shift
  # Private parameters stay on the master after a node exits: none from the last pass.
  python3 -c 'import os, xmlrpc.client; m = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]); m.hasParam("/run.sh", "/poiplan_node")[2] and m.deleteParam("/run.sh", "/poiplan_node")'
  "$node" __name:=poiplan_node _config:="$pass_config" "${node_args[@]}" >"$work/node_$name.log" 2>&1 &
  local node_pid=$!
  pids+=($node_pid)
  echo "--- $name"
  timeout "${driver_timeout:-240}" "$driver" "$pass_config" "$@"
  local code=$?
  if [ $code != 0 ]; then echo "FAIL ($name): ros_test_driver exited $code"; status=1; fi
  if ! kill -0 "$node_pid" 2>/dev/null; then echo "FAIL ($name): poiplan_node is not running any more"; status=1; fi
  if [ $status != 0 ]; then echo "--- node log"; cat "$work/node_$name.log"; fi
  kill "$node_pid" 2>/dev/null; wait "$node_pid" 2>/dev/null
}
# The vehicle is a quadrotor model (ros_test_driver.cpp) in every pass, and every pass checks the
# setpoint's yaw rate, the flown altitude and the flown path's true clearance (issue 22).
fly_once depth --
fly_once cloud -- --cloud
fly_once depth_without_tf _use_tf:=false -- --no-tf
# 3. Issue 22: the vehicle starts facing 2.15 rad away from the goal and flies to it (the timer
#    and horizon-end replans on, so that it gets there); then clouds and odometry in frame 'map',
#    which is not on TF: the node must refuse them and say so in its status.
fly_once turn _overrides:="fly.replan_interval=0.5;fly.replan_distance=2" \
  -- --turn --set fly.replan_interval=0.5 --set fly.replan_distance=2
fly_once foreign_frame -- --foreign-frame
# Issue 26: malformed messages dropped and named, bad goals refused, frames that stop make it
# hover, and it still reaches the goal when they come back.
fly_once hostile _overrides:="fly.replan_interval=0.5;fly.replan_distance=2" \
  -- --hostile --set fly.replan_interval=0.5 --set fly.replan_distance=2
# 4. Issue 22's forest target: legs through a medium forest, 2 by default (about 22 s);
#    POIPLAN_ROS_FOREST_LEGS=10 flies the target's 10 (about 105 s), 0 none (docs/ros.md).
legs=${POIPLAN_ROS_FOREST_LEGS:-2}
if ! [[ "$legs" =~ ^[0-9]+$ ]]; then
  echo "FAIL: POIPLAN_ROS_FOREST_LEGS='$legs' is not a number of legs"; status=1
elif [ "$legs" -gt 0 ]; then
  fly_config=$here/ros_forest.yaml driver_timeout=$((60 + 100 * legs)) \
    fly_once forest -- --forest-legs "$legs"
else
  echo "forest legs not flown (POIPLAN_ROS_FOREST_LEGS=0)"
fi
exit $status
