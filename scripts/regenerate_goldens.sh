#!/usr/bin/env bash
# Regenerates tests/golden/data/ (every built-in scenario, seeds 1 and 2: the
# whole cycles.csv, the metrics of summary.json, the first and last 2 s of
# timeseries.csv, the chapter 5 relay's relay_excursions.csv) from the release
# build. A GoogleTest filter restricts it to some scenarios: a new built-in's
# goldens, without rewriting the others' (which may have gained columns since).
#
# When this is legitimate: only for a documented behaviour change. The commit
# that regenerates the goldens names the change, and docs/FIDELITY.md (and
# docs/VALIDATION.md when its tables move) says what moved and why. A refactor
# never regenerates them: it keeps them byte-identical.
#
# Usage: bash scripts/regenerate_goldens.sh [FILTER]   (after cmake --build --preset release)
#   e.g. bash scripts/regenerate_goldens.sh '*ch5_relay*'   (the two chapter 5 built-ins only)
set -euo pipefail
cd "$(dirname "$0")/.."
binary=build/release/tests/golden/golden_test
if [ ! -x "$binary" ]; then
  echo "regenerate_goldens: $binary not found; build the release preset first" >&2
  exit 1
fi
DWELL_REGENERATE_GOLDENS=1 "$binary" --gtest_brief=1 --gtest_filter="Builtins/Golden.*${1:-}"
git status --short tests/golden/data
