#!/usr/bin/env bash
# Quick start: install dependencies, build dwell, and run the main job on a
# built-in example. Usage: bash scripts/quickstart.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target dwell
echo
echo "\$ build/release/apps/dwell/dwell budget --example ch3-quadcopter"
build/release/apps/dwell/dwell budget --example ch3-quadcopter
