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
  libcairo2-dev libgtest-dev libbenchmark-dev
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

POIPLAN_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  poiplan_install_packages
  build=${1:-$POIPLAN_ROOT/build}; shift || true
  poiplan_build "$build" "$@"
fi
