#!/usr/bin/env bash
# Runs every test: installs dependencies, builds the release preset and runs
# its tests, then does the same under AddressSanitizer + UBSan, then runs the
# Python tests (tests/python, Debian's python3-pytest) against the release
# binary.
# Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
for preset in release asan; do
  echo "== $preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
echo "== python: tests/python with build/release/apps/dwell/dwell"
# Debian's interpreter, not whatever python3 comes first on PATH; no
# .pytest_cache in the tree. pytest exits 5 when it collects no tests: a failure.
status=0
DWELL_BINARY=build/release/apps/dwell/dwell \
PYTHONPATH="python:build/release/python${PYTHONPATH:+:$PYTHONPATH}" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python || status=$?
if [ "$status" -eq 5 ]; then
  echo "test.sh: pytest collected no tests in tests/python" >&2
  exit 1
fi
exit "$status"
