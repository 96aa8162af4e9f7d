#!/usr/bin/python3
"""dwell vs a plain-numpy re-implementation of the ch3-sim closed loop, in one invocation.

Runs, in this order so that both see the same machine load:
  1. sim_bench --benchmark_filter=BM_RunScenario/ch3_sim (R repetitions)
  2. bench/ch3_sim_numpy.py (R runs)
  3. sim_bench again (R repetitions)
and prints simulated seconds per second for both and their ratio, on the
wall clock (what the issue asks for) and on CPU time (steadier when the
machine is shared). Best-of and median are both shown.

Not like for like in dwell's disfavour: dwell integrates the plant with
adaptive Dormand-Prince 5(4) with dense output, samples the region's witness
8 times per step and localises crossings with TOMS 748; the numpy baseline
takes one fixed RK4 step per tick and interpolates crossings linearly.

Usage: /usr/bin/python3 bench/compare_numpy.py [--build DIR] [--repetitions R] [--duration S]
  --build DIR   the build tree holding bench/sim_bench (default build/helper-bench,
                else build/release)
Exit status 0 always when both ran; the target (dwell >= 300x) is reported, not enforced.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TARGET_RATIO = 300.0


def find_sim_bench(build):
    candidates = [build] if build else [os.path.join(ROOT, "build", "helper-bench"), os.path.join(ROOT, "build", "release")]
    for c in candidates:
        path = os.path.join(c, "bench", "sim_bench")
        if os.access(path, os.X_OK):
            return path
    sys.exit(f"compare_numpy: no sim_bench under {', '.join(candidates)}; build it with "
             "cmake --build <build> --target sim_bench")


def run_dwell(sim_bench, repetitions):
    out = subprocess.run(
        [sim_bench, "--benchmark_filter=BM_RunScenario/ch3_sim", "--benchmark_format=json",
         f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=false"],
        check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    wall, cpu = [], []
    for b in runs:
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        # sim_s_per_s is a rate on the wall clock (UseRealTime); 30 s per iteration.
        simulated_per_iteration = b["sim_s_per_s"] * b["real_time"] * scale
        wall.append(b["sim_s_per_s"])
        cpu.append(simulated_per_iteration / (b["cpu_time"] * scale))
    return wall, cpu


def run_numpy(repetitions, duration):
    wall, cpu, metrics = [], [], None
    for _ in range(repetitions):
        out = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "ch3_sim_numpy.py"), "--json",
                              "--duration", str(duration)], check=True, capture_output=True, text=True).stdout
        metrics = json.loads(out)
        wall.append(metrics["sim_s_per_s"])
        cpu.append(metrics["sim_s_per_cpu_s"])
    return wall, cpu, metrics


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--build", help="build directory with bench/sim_bench")
    p.add_argument("--repetitions", type=int, default=3)
    p.add_argument("--duration", type=float, default=30.0, help="numpy baseline: simulated seconds (default 30)")
    a = p.parse_args(argv)
    sim_bench = find_sim_bench(a.build)
    with open("/proc/loadavg") as f:
        load_before = f.read().split()[:3]

    dwell_wall, dwell_cpu = run_dwell(sim_bench, a.repetitions)
    numpy_wall, numpy_cpu, metrics = run_numpy(a.repetitions, a.duration)
    w, c = run_dwell(sim_bench, a.repetitions)
    dwell_wall += w
    dwell_cpu += c
    with open("/proc/loadavg") as f:
        load_after = f.read().split()[:3]

    print(f"ch3-sim, {len(dwell_wall)} dwell runs (sim_bench), {len(numpy_wall)} numpy runs; "
          f"load average {' '.join(load_before)} -> {' '.join(load_after)} on {os.cpu_count()} cores")
    print(f"numpy baseline: mean max dwell {metrics['mean_max_dwell_s']:.3f} s (dwell run ch3-sim: 2.163 s), "
          f"mean min dwell {metrics['mean_min_dwell_s']:.3f} s (1.022 s), "
          f"mean time outside {metrics['mean_outside_s']:.3f} s (1.840 s)")
    print(f"{'simulated s per s':<22}{'dwell':>12}{'numpy':>12}{'ratio':>10}")
    for clock, dw, nw in (("wall", dwell_wall, numpy_wall), ("cpu", dwell_cpu, numpy_cpu)):
        for stat, f in (("best", max), ("median", statistics.median)):
            d, n = f(dw), f(nw)
            print(f"{clock + ' ' + stat:<22}{d:>12.1f}{n:>12.2f}{d / n:>9.0f}x")
    ratio = statistics.median(dwell_wall) / statistics.median(numpy_wall)
    verdict = "meets" if ratio >= TARGET_RATIO else "misses"
    print(f"wall-clock median ratio {ratio:.0f}x {verdict} the target of {TARGET_RATIO:.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
