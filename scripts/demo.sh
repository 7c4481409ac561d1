#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds, and
# runs poiplan. Until the planner lands this lists the plugins.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
poiplan_install_packages
poiplan_build "$POIPLAN_ROOT/build"
"$POIPLAN_ROOT/build/bin/poiplan" plugins
