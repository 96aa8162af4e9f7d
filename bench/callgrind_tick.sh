#!/usr/bin/env bash
# Instructions per Supervisor::Step tick (and per simulated tick of the whole
# ch3-sim closed loop), counted by valgrind's callgrind, against a hand count
# of the arithmetic a tick needs (bench/README.md, "The floor").
#
#   bench/callgrind_tick.sh [--build DIR] [--mode replay|measured|unmeasured] [--n1 N] [--n2 N] [--no-sim] [--top K]
#
# Everything before the driver's loop (loading the scenario, recording the
# closed loop it replays) is the same in both runs, so
#   Ir per tick = (Ir(N2) - Ir(N1)) / (N2 - N1)
# has it subtracted exactly. The defaults N1 = 30001, N2 = 60002 differ by one
# whole ch3-sim recording, so the difference is the mean over a full run of
# the loop (10 excursions; 36 % of the ticks measured in "replay").
# The same differencing over 1 and 3 RunScenario() calls gives the whole
# simulator's instructions per tick (--no-sim skips it).
# Per-function rows are inclusive costs, differenced the same way; they nest
# (Evaluate includes EvaluateReferencePoints), so they do not add up.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
build=""
mode="replay"
n1=30001
n2=60002
sim=1
top=18
# Hand counts of the floating-point operations of one ch3-sim tick, n = 3
# (bench/README.md, "The floor"): Supervisor::Step on a measured tick with a
# blending partition; the whole loop with the plant as one RK4 step (the numpy
# baseline's algorithm) and as one Dormand-Prince 5(4) step (dwell's default),
# with the simulator's error norms and the bound that skips the crossing
# search (most ticks; a tick near the boundary adds the search).
floor_flops=310
floor_loop_rk4=465
floor_loop_dwell=640

while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --mode) mode="$2"; shift 2 ;;
    --n1) n1="$2"; shift 2 ;;
    --n2) n2="$2"; shift 2 ;;
    --no-sim) sim=0; shift ;;
    --top) top="$2"; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "callgrind_tick.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ -z "$build" ]]; then
  for c in "$root/build/helper-bench" "$root/build/release"; do
    if [[ -x "$c/bench/supervisor_tick_driver" ]]; then build="$c"; break; fi
  done
fi
driver="$build/bench/supervisor_tick_driver"
if [[ ! -x "$driver" ]]; then
  echo "callgrind_tick.sh: no supervisor_tick_driver under '${build:-build/helper-bench}';" \
       "build it: cmake --build <build> --target supervisor_tick_driver" >&2
  exit 2
fi
command -v valgrind >/dev/null || { echo "callgrind_tick.sh: valgrind is not installed" >&2; exit 2; }
(( n2 > n1 )) || { echo "callgrind_tick.sh: need --n2 > --n1" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/callgrind_tick.XXXXXX")"
trap 'rm -rf "$work"' EXIT

profile() {  # profile <out> <args...>
  local out="$1"; shift
  valgrind --tool=callgrind --callgrind-out-file="$out" "$driver" "$@" 2>"$out.log" >"$out.stdout"
  callgrind_annotate --inclusive=yes --threshold=100 "$out" >"$out.txt" 2>/dev/null
}

report() {  # report <title> <out1> <out2> <ticks1> <ticks2> <flops[:label][/flops[:label]...]>
  /usr/bin/python3 - "$@" "$top" <<'PY'
import re, sys
title, f1, f2, n1, n2, floors, top = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6], int(sys.argv[7])

def totals(path):
    m = re.search(r"Collected : (\d+)", open(path + ".log").read())
    return int(m.group(1))

def short(name):
    name = re.sub(r" \[[^\]]*\]$", "", name)        # object file
    name = re.sub(r"^(\?\?\?|[^ :]*\.(c|cc|cpp|h|hpp|S|s)):", "", name)  # source file
    depth, out = 0, ""
    for ch in name:                                   # drop template and argument lists
        if ch in "<(":
            depth += 1
            if depth == 1:
                out += "<>" if ch == "<" else "()"
        elif ch in ">)":
            depth -= 1
        elif depth == 0:
            out += ch
    return out.replace("boost::numeric::odeint::", "odeint::").replace("dwell::", "")

def inclusive(path):
    costs = {}
    for line in open(path + ".txt", errors="replace"):
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+(\S.*)$", line)
        if m and "PROGRAM TOTALS" not in line:
            costs[m.group(2)] = costs.get(m.group(2), 0) + int(m.group(1).replace(",", ""))
    return costs

def calls(path):
    names, counts, cfn = {}, {}, None
    def resolve(s):
        m = re.match(r"\((\d+)\)(?: (.*))?", s)
        if not m:
            return s
        if m.group(2):
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), s)
    for line in open(path, errors="replace"):
        if line.startswith("fn="):
            resolve(line[3:].strip())
        elif line.startswith("cfn="):
            cfn = resolve(line[4:].strip())
        elif line.startswith("calls="):
            counts[cfn] = counts.get(cfn, 0) + int(line[6:].split()[0])
    return {short(k): v for k, v in counts.items()}

dn = n2 - n1
per_tick = (totals(f2) - totals(f1)) / dn
print(f"== {title}")
print(f"   Ir total: {totals(f1):,} ({n1} ticks), {totals(f2):,} ({n2} ticks)")
print(f"   instructions per tick: {per_tick:,.0f}")
for entry in floors.split("/"):
    value, _, label = entry.partition(":")
    what = f" ({label})" if label else ""
    print(f"   floor (hand count){what}: ~{float(value):.0f} flops per tick -> "
          f"{per_tick / float(value):.1f} instructions per needed flop")
c1, c2 = inclusive(f1), inclusive(f2)
k1, k2 = calls(f1), calls(f2)
rows = []
for name in c2:
    d = (c2[name] - c1.get(name, 0)) / dn
    if d > 0.01 * per_tick:
        s = short(name)
        rows.append((d, s, (k2.get(s, 0) - k1.get(s, 0)) / dn))
rows.sort(reverse=True)
print(f"   {'Ir/tick':>8} {'share':>6} {'calls/tick':>10}  function (inclusive)")
seen = set()
for d, s, c in rows:
    if s in seen or s in ("", "()", "main", "__libc_start_main@@GLIBC_2.34") or s.startswith("0x"):
        continue
    seen.add(s)
    print(f"   {d:>8,.0f} {100 * d / per_tick:>5.1f}% {c:>10.2f}  {s}")
    if len(seen) >= top:
        break
PY
}

echo "driver: $driver (mode $mode); valgrind $(valgrind --version | sed 's/valgrind-//')"
profile "$work/tick1" "$n1" "$mode"
profile "$work/tick2" "$n2" "$mode"
report "Supervisor::Step, ch3-sim supervisor, mode $mode" "$work/tick1" "$work/tick2" "$n1" "$n2" "$floor_flops"

if (( sim )); then
  # 30001 ticks per ch3-sim run; the plant by RK4 (the numpy baseline's integrator), then by the default DP5(4).
  profile "$work/rk4_1" 1 run ch3-sim timing.plant_integrator=rk4
  profile "$work/rk4_3" 3 run ch3-sim timing.plant_integrator=rk4
  report "whole closed loop (RunScenario ch3-sim, timing.plant_integrator=rk4), per simulated tick" \
    "$work/rk4_1" "$work/rk4_3" 30001 90003 "$floor_loop_rk4:plant as one RK4 step"
  profile "$work/run1" 1 run
  profile "$work/run3" 3 run
  report "whole closed loop (RunScenario ch3-sim, default dopri5 plant), per simulated tick" \
    "$work/run1" "$work/run3" 30001 90003 "$floor_loop_dwell:plant as one Dormand-Prince 5(4) step"
fi
