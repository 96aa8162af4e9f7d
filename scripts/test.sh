#!/usr/bin/env bash
# Runs every test: installs dependencies, builds the release preset (with the
# ROS 1 nodes of ros/) and runs its tests (with closed loops over a ROS master on 127.0.0.1), then does the same under AddressSanitizer + UBSan, then runs the
# Python tests (tests/python, Debian's python3-pytest) against the release
# binary.
# Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
for preset in release asan; do
  echo "== $preset: configure, build, test"
  # The ROS 1 nodes (ros/) and their closed-loop tests in the release build
  # only; the asan preset has DWELL_ROS=OFF (CI time).
  ros=()
  if [ "$preset" = release ]; then ros=(-DDWELL_ROS=ON); fi
  cmake --preset "$preset" "${ros[@]}" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
echo "== python: tests/python with build/release/apps/dwell/dwell"
# Debian's interpreter, not whatever python3 comes first on PATH; no
# .pytest_cache in the tree; two workers (python3-pytest-xdist), one per core,
# the tests of one built-in scenario on one worker (its run and report are made once).
# pytest exits 5 when it collects no tests: a failure.
status=0
DWELL_BINARY=build/release/apps/dwell/dwell \
PYTHONPATH="python:build/release/python${PYTHONPATH:+:$PYTHONPATH}" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider -n 2 --dist loadgroup tests/python || status=$?
if [ "$status" -eq 5 ]; then
  echo "test.sh: pytest collected no tests in tests/python" >&2
  exit 1
fi
exit "$status"
