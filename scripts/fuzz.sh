#!/usr/bin/env bash
# Fuzzes what reads a user's text (fuzz/README.md): each libFuzzer target of
# fuzz/ runs RUNS executions from its committed corpus (fuzz/corpus/NAME),
# keeping what it finds new in BUILD/fuzz/corpus/NAME, and prints libFuzzer's
# final statistics. A finding (crash, sanitizer report, an exception other
# than a one-line std::invalid_argument, a hang over 10 s, memory over 2 GB)
# stops that target, is saved as BUILD/fuzz/artifacts/NAME-*, and makes this
# script exit 1. BUILD: the fuzz preset's tree (build/fuzz), or --build DIR
# (a tree configured with DWELL_FUZZ=ON).
#
#   bash scripts/fuzz.sh                      # scenario, overrides, budget: 10^6 runs each
#   bash scripts/fuzz.sh --runs 100000 budget
#   bash scripts/fuzz.sh --merge              # then fold the new inputs into fuzz/corpus (minimised)
#   bash scripts/fuzz.sh --max-len 256 overrides   # inputs of at most 256 bytes (libFuzzer's -max_len)
#
# Build first: cmake --preset fuzz && cmake --build --preset fuzz
set -euo pipefail
cd "$(dirname "$0")/.."

runs=1000000
max_len=
merge=0
tree=
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --merge) merge=1; shift ;;
    --max-len) max_len="${2:?--max-len needs a number of bytes}"; shift 2 ;;
    --build) tree="${2:?--build needs a build directory}"; shift 2 ;;
    scenario|overrides|budget) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1'; expected --runs N, --max-len N, --merge, --build DIR or a target (scenario, overrides, budget)" >&2; exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scenario overrides budget)
case "$runs" in ''|*[!0-9]*) echo "fuzz.sh: --runs $runs: expected a whole number of executions" >&2; exit 2 ;; esac
limit=()
if [ -n "$max_len" ]; then
  case "$max_len" in *[!0-9]*|0) echo "fuzz.sh: --max-len $max_len: expected a whole number of bytes >= 1" >&2; exit 2 ;; esac
  limit=(-max_len="$max_len")
fi

[ -n "$tree" ] || tree=build/fuzz
build="$tree/fuzz"
status=0
for t in "${targets[@]}"; do
  binary="$build/${t}_fuzz"
  if [ ! -x "$binary" ]; then
    echo "fuzz.sh: no $binary (build it: cmake --preset fuzz && cmake --build --preset fuzz)" >&2
    exit 2
  fi
  mkdir -p "$build/corpus/$t" "$build/artifacts"
  echo "== $t: $runs runs"
  start=$(date +%s)
  if ! "$binary" -runs="$runs" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$build/corpus/$t" "fuzz/corpus/$t" 2>"$build/$t.log"; then
    echo "fuzz.sh: $t: FINDING (log $build/$t.log, input under $build/artifacts/)" >&2
    tail -n 30 "$build/$t.log" >&2
    status=1
    continue
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb|new_units_added)" "$build/$t.log" || true
  echo "$t: $(($(date +%s) - start)) s, 0 findings"
  if [ "$merge" -eq 1 ]; then
    "$binary" -merge=1 "fuzz/corpus/$t" "$build/corpus/$t" 2>>"$build/$t.log"
    echo "$t: corpus $(ls "fuzz/corpus/$t" | wc -l) files"
  fi
done
exit "$status"
