#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, as root) and builds poiplan.
#   scripts/setup.sh [BUILD_DIR] [extra cmake arguments...]
# Sourced by scripts/demo.sh and scripts/test.sh; safe to run again.
set -euo pipefail

POIPLAN_PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libnlopt-cxx-dev coinor-libipopt-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libfcl-dev libyaml-cpp-dev libnanoflann-dev libcli11-dev nlohmann-json3-dev libspdlog-dev
  libcairo2-dev libgtest-dev libbenchmark-dev ccache
  pybind11-dev python3-dev python3-numpy python3-pytest parallel
  libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libtrajectory-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev
  python3-rosmaster python3-roslaunch
  libjs-three chromium chromium-driver python3-selenium
)

poiplan_install_packages() {
  local missing=()
  for p in "${POIPLAN_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then return 0; fi
  echo "poiplan: installing ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "poiplan: run as root, or install: ${missing[*]}" >&2; exit 2; }
    sudo=sudo
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

poiplan_build() {
  local dir=$1; shift
  cmake -S "$POIPLAN_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build "$dir" -j "$(nproc 2>/dev/null || echo 2)"
}

# The sanitizer build of scripts/test.sh: -O1 without debug info (about half the compile
# time of RelWithDebInfo, and reports still name the functions), no benchmarks.
poiplan_build_sanitized() {
  poiplan_build "$1" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1" \
    -DPOIPLAN_SANITIZE=ON -DPOIPLAN_BUILD_BENCHMARKS=OFF
}

POIPLAN_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# ccache (used by CMakeLists.txt when installed) hashes paths relative to the clone, so that
# another clone of the same sources, CI's for one, reuses what this one compiled.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$POIPLAN_ROOT}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  poiplan_install_packages
  build=${1:-$POIPLAN_ROOT/build}; shift || true
  poiplan_build "$build" "$@"
fi
