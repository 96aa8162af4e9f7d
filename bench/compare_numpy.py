#!/usr/bin/python3
"""dwell vs a plain-numpy re-implementation of the ch3-sim closed loop, in one invocation.

Runs, in this order so that both see the same machine load:
  1. sim_bench ch3_sim_rk4 and ch3_sim (R repetitions each)
  2. bench/ch3_sim_numpy.py (R runs)
  3. sim_bench again (R repetitions each)
and prints simulated seconds per second for each and the ratios, on the
wall clock (what the issue asks for) and on CPU time (steadier when the
machine is shared). Best-of and median are both shown.

Two dwell configurations:
  rk4     timing.plant_integrator=rk4: the plant takes one RK4 step per 1 ms
          tick, as the numpy baseline does: the like-for-like comparison, on
          which the bar (dwell >= 200x numpy) is judged;
  dopri5  the scenario's default plant, adaptive Dormand-Prince 5(4) with dense
          output (more work per tick than the baseline).
Both search for crossings only in ticks that can reach the region boundary and
localise them with TOMS 748; the numpy baseline interpolates linearly.

A third column, "plain C++" (bench/ch3_sim_plain_bench.cpp, run in the same two
rounds), is the numpy script translated line by line into hand-fused C++ with
fixed-size 3-vectors: not dwell, but the practical floor for this arithmetic,
so the report says how far dwell's general seams (runtime dimension, virtual
models, regions and paths, Odeint steppers) are from it.

Usage: /usr/bin/python3 bench/compare_numpy.py [--build DIR] [--repetitions R] [--duration S]
  --build DIR   the build tree holding bench/sim_bench and bench/ch3_sim_plain_bench (default build/helper-bench,
                else build/release)
Exit status 0 always when both ran; the bars (dwell rk4 >= 200x numpy and within 2.5x of the plain C++
loop; issue 3's 300x was withdrawn, issue 10 restates the bar) are reported, not enforced.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NUMPY_BAR = 200.0  # dwell rk4 at least this many times the numpy loop
PLAIN_BAR = 2.5    # dwell rk4 at most this many times slower than the hand-fused C++ loop


def find_sim_bench(build):
    candidates = [build] if build else [os.path.join(ROOT, "build", "helper-bench"), os.path.join(ROOT, "build", "release")]
    for c in candidates:
        path = os.path.join(c, "bench", "sim_bench")
        if os.access(path, os.X_OK):
            return path
    sys.exit(f"compare_numpy: no sim_bench under {', '.join(candidates)}; build it with "
             "cmake --build <build> --target sim_bench")


def run_dwell(sim_bench, repetitions, benchmark):
    return run_benchmark(sim_bench, repetitions, f"BM_RunScenario/{benchmark}/")


def run_benchmark(executable, repetitions, name_filter):
    out = subprocess.run(
        [executable, f"--benchmark_filter={name_filter}", "--benchmark_format=json",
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

    plain_bench = os.path.join(os.path.dirname(sim_bench), "ch3_sim_plain_bench")
    if not os.access(plain_bench, os.X_OK):
        sys.exit(f"compare_numpy: no {plain_bench}; build it with cmake --build <build> --target ch3_sim_plain_bench")
    variants = {"rk4": "ch3_sim_rk4", "dopri5": "ch3_sim"}
    dwell = {name: ([], []) for name in list(variants) + ["plain"]}

    def run_all_dwell():
        for name, benchmark in variants.items():
            w, c = run_dwell(sim_bench, a.repetitions, benchmark)
            dwell[name][0].extend(w)
            dwell[name][1].extend(c)
        w, c = run_benchmark(plain_bench, a.repetitions, "BM_PlainLoop/ch3_sim/")
        dwell["plain"][0].extend(w)
        dwell["plain"][1].extend(c)

    run_all_dwell()
    numpy_wall, numpy_cpu, metrics = run_numpy(a.repetitions, a.duration)
    run_all_dwell()
    with open("/proc/loadavg") as f:
        load_after = f.read().split()[:3]

    print(f"ch3-sim, {len(dwell['rk4'][0])} dwell runs per plant integrator (sim_bench), {len(numpy_wall)} numpy "
          f"runs; load average {' '.join(load_before)} -> {' '.join(load_after)} on {os.cpu_count()} cores")
    print(f"numpy baseline: mean max dwell {metrics['mean_max_dwell_s']:.3f} s (dwell run ch3-sim: 2.163 s), "
          f"mean min dwell {metrics['mean_min_dwell_s']:.3f} s (1.022 s), "
          f"mean time outside {metrics['mean_outside_s']:.3f} s (1.840 s)")
    print(f"{'simulated s per s':<16}{'dwell rk4':>11}{'dwell dopri5':>14}{'plain C++':>11}{'numpy':>9}"
          f"{'rk4 ratio':>11}{'dopri5 ratio':>14}{'plain ratio':>13}")
    for clock, index, nw in (("wall", 0, numpy_wall), ("cpu", 1, numpy_cpu)):
        for stat, f in (("best", max), ("median", statistics.median)):
            r, d, pl, n = f(dwell["rk4"][index]), f(dwell["dopri5"][index]), f(dwell["plain"][index]), f(nw)
            print(f"{clock + ' ' + stat:<16}{r:>11.1f}{d:>14.1f}{pl:>11.1f}{n:>9.2f}"
                  f"{r / n:>10.0f}x{d / n:>13.0f}x{pl / n:>12.0f}x")
    numpy_median = statistics.median(numpy_wall)
    like = statistics.median(dwell["rk4"][0]) / numpy_median
    default = statistics.median(dwell["dopri5"][0]) / numpy_median
    verdict = "meets" if like >= NUMPY_BAR else "misses"
    plain = statistics.median(dwell["plain"][0]) / numpy_median
    plain_verdict = "meets" if plain / like <= PLAIN_BAR else "misses"
    print(f"wall-clock median ratio, same integrator as the baseline (rk4): {like:.0f}x {verdict} the bar of "
          f"{NUMPY_BAR:.0f}x; with dwell's default dopri5 plant: {default:.0f}x")
    print(f"plain hand-fused C++ of the same loop: {plain:.0f}x numpy, {plain / like:.2f}x dwell rk4: "
          f"{plain_verdict} the bar of {PLAIN_BAR:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
