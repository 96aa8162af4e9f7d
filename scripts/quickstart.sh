#!/usr/bin/env bash
# Quick start: install dependencies, build dwell, and run the main job: the
# dwell-time budget of a built-in example, then the closed-loop simulation of
# the Section 3.6 scenario into runs/ch3-sim. Usage: bash scripts/quickstart.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target dwell
echo
echo "\$ build/release/apps/dwell/dwell budget --example ch3-quadcopter"
build/release/apps/dwell/dwell budget --example ch3-quadcopter
echo
echo "\$ build/release/apps/dwell/dwell run ch3-sim -o runs/ch3-sim"
build/release/apps/dwell/dwell run ch3-sim -o runs/ch3-sim
