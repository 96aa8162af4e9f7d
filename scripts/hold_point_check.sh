#!/usr/bin/env bash
# The hold point's check of docs/FIDELITY.md ("The hold point"): runs a
# scenario for seeds 1..SEEDS with `dwell run` and sums, over all of them, the
# exits before the planned minimum dwell (min_dwell_shortfalls), the budgets
# started above the threshold (threshold_violations) and the exits above it at
# the supervisor's t_u only (exits_above_threshold) of summary.json. For every
# cycle of either kind it also reads timeseries.csv: the value of the
# threshold's quantity at the first crossing of dF after the excursion began,
# and whether a graze came first: a crossing of dF before cycles.csv's exit,
# the supervisor's t_u.
#
#   bash scripts/hold_point_check.sh                                  # ch3-sim, seeds 1..1000, defaults
#   bash scripts/hold_point_check.sh --set dwell.V_T=3e-8             # a tight threshold
#   bash scripts/hold_point_check.sh --set planner.hold_point=boundary
#
# Arguments: extra `dwell run` flags for every seed. Environment: DWELL (the
# binary; default build/release/apps/dwell/dwell), SCENARIO (default
# ch3-sim), SEEDS (default 1000), JOBS (default: all cores), OUT (default
# runs/hold-point-check, emptied first).
set -euo pipefail
cd "$(dirname "$0")/.."

DWELL=${DWELL:-build/release/apps/dwell/dwell}
SCENARIO=${SCENARIO:-ch3-sim}
SEEDS=${SEEDS:-1000}
JOBS=${JOBS:-$(nproc)}
OUT=${OUT:-runs/hold-point-check}

if [[ ! -x "$DWELL" ]]; then
  echo "hold_point_check.sh: no dwell binary at $DWELL (build it: cmake --build --preset release --target dwell, or set DWELL=)" >&2
  exit 2
fi
rm -rf "$OUT"
mkdir -p "$OUT"
echo "\$ $DWELL run $SCENARIO --seed N $* --no-report -o $OUT/N   (N = 1..$SEEDS, $JOBS at a time)"
export DWELL SCENARIO OUT
# Each run's time series (about 10 MB) is kept only when the run counted a cycle of either kind: the
# check reads nothing else from it, and 1000 full runs would take about 10 GB.
seq 1 "$SEEDS" | xargs -P "$JOBS" -I{} bash -c '"$DWELL" run "$SCENARIO" --seed {} "$@" --no-report -o "$OUT/{}" >/dev/null &&
  { ! { grep -q "\"threshold_violations\": 0," "$OUT/{}/summary.json" &&
        grep -q "\"exits_above_threshold\": 0," "$OUT/{}/summary.json"; } || rm -f "$OUT/{}/timeseries.csv"; }' _ "$@"

/usr/bin/python3 - "$OUT" "$SEEDS" <<'EOF'
import csv, json, sys

out, seeds = sys.argv[1], int(sys.argv[2])
total = {"cycles": 0, "min_dwell_shortfalls": 0, "threshold_violations": 0, "exits_above_threshold": 0,
         "violations": 0}
threshold = None
# per kind: cycles, below the threshold at the first crossing of dF, a graze before t_u
kinds = {"violation": [0, 0, 0], "t_u only": [0, 0, 0]}
for seed in range(1, seeds + 1):
    run = f"{out}/{seed}"
    summary = json.load(open(f"{run}/summary.json"))
    metrics = summary["metrics"]
    threshold = metrics["threshold"]
    for key in total:
        total[key] += metrics[key]
    if not metrics["threshold_violations"] and not metrics["exits_above_threshold"]:
        continue
    series = list(csv.reader(open(f"{run}/timeseries.csv")))
    column = {name: k for k, name in enumerate(series[0])}
    quantity = column["V"] if summary.get("threshold_quantity") == "V" else column["e_hat"]
    for cycle in csv.DictReader(open(f"{run}/cycles.csv")):
        if cycle["threshold_violated"] == "1":
            kind = kinds["violation"]
        elif cycle["exit_s"] != "-1" and float(cycle["value_at_exit"]) > threshold * (1 + 1e-9):
            kind = kinds["t_u only"]
        else:
            continue
        kind[0] += 1
        t_u, exit_s = float(cycle["excursion_start_s"]), float(cycle["exit_s"])
        period = summary["control_period_s"]
        crossings, previous = [], None  # (time, value) at the first tick outside F of each spell
        for row in series[1:]:
            t = float(row[0])
            if t < t_u - 1e-9:
                continue
            if t > exit_s + period + 1e-9:
                break
            inside = row[column["inside"]]
            if previous == "1" and inside == "0":
                crossings.append((t, float(row[quantity])))
            previous = inside
        kind[1] += bool(crossings) and crossings[0][1] <= threshold
        kind[2] += any(t < exit_s - 1e-9 for t, _ in crossings)
print(f"{seeds} seeds: {total['cycles']} cycles, {total['min_dwell_shortfalls']} min_dwell_shortfalls, "
      f"{total['threshold_violations']} threshold_violations, {total['exits_above_threshold']} exits_above_threshold, "
      f"{total['violations']} violations")
for name, (n, below, grazed) in kinds.items():
    if n:
        what = "budgets started above" if name == "violation" else "exits above at t_u only, of"
        print(f"of the {n} {what} the threshold {threshold:g}: {below} were below it at the first crossing of dF "
              f"after the excursion began, {grazed} came after a graze")
EOF
