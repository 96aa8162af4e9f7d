#!/usr/bin/env bash
# Regenerates tests/golden/data/ (every built-in scenario, seeds 1 and 2: the
# whole cycles.csv, the metrics of summary.json, the first and last 2 s of
# timeseries.csv) from the release build.
#
# When this is legitimate: only for a documented behaviour change. The commit
# that regenerates the goldens names the change, and docs/FIDELITY.md (and
# docs/VALIDATION.md when its tables move) says what moved and why. A refactor
# never regenerates them: it keeps them byte-identical.
#
# Usage: bash scripts/regenerate_goldens.sh   (after cmake --build --preset release)
set -euo pipefail
cd "$(dirname "$0")/.."
binary=build/release/tests/golden/golden_test
if [ ! -x "$binary" ]; then
  echo "regenerate_goldens: $binary not found; build the release preset first" >&2
  exit 1
fi
DWELL_REGENERATE_GOLDENS=1 "$binary" --gtest_brief=1
git status --short tests/golden/data
