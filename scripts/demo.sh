#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds, and
# plans a trajectory through a generated medium-density forest with the
# paper's method (configs/default.yaml), writing out/default/{trajectory.csv,
# report.json, plan.png, config.yaml}.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
poiplan_install_packages
poiplan_build "$POIPLAN_ROOT/build"
cd "$POIPLAN_ROOT"
build/bin/poiplan plugins
build/bin/poiplan plan configs/default.yaml --out out/default
echo "open out/default/plan.png to see the plan" >&2
