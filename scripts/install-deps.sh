#!/usr/bin/env bash
# Installs dwell's build and test dependencies from Debian 12's archive (ROS 1
# included: the nodes in ros/, ros/README.md).
# Idempotent: does nothing when every package is already installed; runs
# `apt-get update` at most once, and only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-14 libclang-rt-14-dev lld
  libeigen3-dev libboost-dev libboost-math-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  python3 python3-numpy python3-matplotlib python3-pytest python3-pytest-xdist
  python3-dev pybind11-dev python3-pandas python3-distributed python3-yaml
  libroscpp-dev libgeometry-msgs-dev libnav-msgs-dev libdiagnostic-msgs-dev libros-rosgraph-msgs-dev
  librosbag-dev libvisualization-msgs-dev libtf2-msgs-dev python3-rosbag
  python3-rosmaster python3-rospy python3-geometry-msgs python3-diagnostic-msgs python3-rosgraph-msgs
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
