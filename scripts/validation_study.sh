#!/usr/bin/env bash
# The large validation study of docs/VALIDATION.md: Monte-Carlo sweeps of
# ch3-sim and ch4-reset over SAMPLES seeds at disturbance.scale 1 (inside the
# bound the design assumes), 2 and 3 (above it), then the summary tables and
# the histogram of peak/bound (docs/validation_histogram.png).
#
#   bash scripts/validation_study.sh                  # 1000 seeds per scale, full durations
#   SAMPLES=200 bash scripts/validation_study.sh      # a quicker look
#   EXTRA="--duration 20" bash scripts/validation_study.sh   # shorter runs
#
# Environment: DWELL (the binary; default build/release/apps/dwell/dwell),
# SAMPLES (per scale, default 1000), JOBS (default: all cores), SEED (master
# seed, default 1), OUT (default runs/validation), SCALES (default 1,2,3),
# EXTRA (more `dwell sweep` flags for both scenarios), FIGURE (default
# docs/validation_histogram.png; empty to skip).
# Interrupted? Run the same command again: each sweep resumes where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."

DWELL=${DWELL:-build/release/apps/dwell/dwell}
SAMPLES=${SAMPLES:-1000}
JOBS=${JOBS:-$(nproc)}
SEED=${SEED:-1}
OUT=${OUT:-runs/validation}
SCALES=${SCALES:-1,2,3}
EXTRA=${EXTRA:-}
FIGURE=${FIGURE-docs/validation_histogram.png}

if [[ ! -x "$DWELL" ]]; then
  echo "validation_study.sh: no dwell binary at $DWELL (build it: cmake --build --preset release --target dwell, or set DWELL=)" >&2
  exit 2
fi

for scenario in ch3-sim ch4-reset; do
  echo "\$ $DWELL sweep $scenario --samples $SAMPLES --grid disturbance.scale=$SCALES --seed $SEED -j $JOBS $EXTRA -o $OUT/$scenario"
  # shellcheck disable=SC2086  # EXTRA is a list of flags
  "$DWELL" sweep "$scenario" --samples "$SAMPLES" --grid "disturbance.scale=$SCALES" --seed "$SEED" -j "$JOBS" $EXTRA \
    -o "$OUT/$scenario"
  echo
done

if [[ -n "$FIGURE" ]]; then
  # Debian's interpreter, which has python3-matplotlib and python3-numpy
  # (apt-get install -y python3-matplotlib python3-numpy).
  /usr/bin/python3 scripts/validation_figure.py "$OUT/ch3-sim" "$OUT/ch4-reset" -o "$FIGURE"
  echo "figure: $FIGURE"
fi
