#!/usr/bin/env bash
# Peak memory of `dwell run` against the length of the run (issue 11, "Flat
# memory"): ch4-reset with record_every 100 for 10^4, 10^5 and 10^6 simulated
# seconds, each under /usr/bin/time (maximum resident set size). The target:
# at most 50 MB at 10^6 s, and about the same at every length.
#
#   bench/memory_bench.sh [--build DIR] [--durations "1e4 1e5 1e6"]
#
# Prints one line per duration (peak MB, wall s) and whether the longest run
# is within the target; exit status 1 when it is not (or a run failed), so a
# regression does not read as a pass. About 2 minutes for 10^6 s.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
build="$root/build/release"
durations="1e4 1e5 1e6"
target_mb=50

while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --durations) durations="$2"; shift 2 ;;
    *) echo "memory_bench.sh: unknown argument '$1'; expected --build DIR or --durations \"D1 D2 ...\"" >&2; exit 2 ;;
  esac
done
dwell="$build/apps/dwell/dwell"
[[ -x "$dwell" ]] || { echo "memory_bench.sh: no $dwell; build it with cmake --build $build --target dwell" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "memory_bench.sh: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
peak_kb=0
printf '%-12s %10s %8s %10s\n' "duration_s" "peak_MB" "wall_s" "rows"
for d in $durations; do
  out="$scratch/run-$d"
  if ! /usr/bin/time -f "%M %e" -o "$scratch/time-$d" "$dwell" run ch4-reset --duration "$d" \
      --set output.record_every=100 --no-report -q -o "$out" >/dev/null; then
    echo "memory_bench.sh: dwell run ch4-reset --duration $d failed" >&2
    exit 1
  fi
  read -r kb wall < "$scratch/time-$d"
  rows=$(( $(wc -l < "$out/timeseries.csv") - 1 ))
  printf '%-12s %10.1f %8.1f %10d\n' "$d" "$(awk -v kb="$kb" 'BEGIN { print kb / 1024 }')" "$wall" "$rows"
  peak_kb=$kb
  rm -rf "$out"
done
peak_mb=$(awk -v kb="$peak_kb" 'BEGIN { print kb / 1024 }')
if awk -v mb="$peak_mb" -v target="$target_mb" 'BEGIN { exit !(mb <= target) }'; then
  printf 'longest run: %.1f MB <= %d MB: within the target\n' "$peak_mb" "$target_mb"
else
  printf 'longest run: %.1f MB > %d MB: OVER the target\n' "$peak_mb" "$target_mb"
  exit 1
fi
