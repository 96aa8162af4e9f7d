#!/usr/bin/env bash
# Runs every test: installs dependencies, builds the release preset and runs
# its tests, then does the same under AddressSanitizer + UBSan.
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
