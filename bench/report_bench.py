#!/usr/bin/python3
"""Speed of the report: every figure and report.html of a ch3-sim run (30 s
simulated at 1 kHz, 30 001 rows) rendered on one process, as `dwell report`
does with one job. Target: under 8 s of CPU (bench/README.md).

Usage: /usr/bin/python3 bench/report_bench.py [--build DIR] [--repetitions R]
  --build DIR   the build tree holding apps/dwell/dwell and python/ (default build/release)

Prints the wall and CPU seconds of each repetition and their medians. It
measures; the figure is read against the target by whoever runs it (a timed
assertion in the tests would fail on a loaded machine, not on slow code).
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET_CPU_S = 8.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    parser.add_argument("--repetitions", type=int, default=3)
    args = parser.parse_args()
    if args.repetitions < 1:
        sys.exit(f"report_bench: --repetitions {args.repetitions}: expected at least 1")
    binary = os.path.join(args.build, "apps", "dwell", "dwell")
    if not os.access(binary, os.X_OK):
        sys.exit(f"report_bench: no {binary}; build it with cmake --build --preset release")
    sys.path[:0] = [os.path.join(ROOT, "python"), os.path.join(args.build, "python")]
    from dwell.report import make_report  # noqa: E402 (needs the path above)

    with tempfile.TemporaryDirectory(prefix="dwell-report-bench-") as scratch:
        data = os.path.join(scratch, "data")
        subprocess.run([binary, "run", "ch3-sim", "-o", data, "-q", "--no-report"], check=True, stdout=subprocess.DEVNULL)
        walls, cpus = [], []
        for i in range(args.repetitions):
            directory = os.path.join(scratch, f"run-{i}")
            shutil.copytree(data, directory)
            start, cpu = time.perf_counter(), time.process_time()
            make_report(directory, jobs=1)
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
            print(f"repetition {i + 1}: {walls[-1]:.2f} s wall, {cpus[-1]:.2f} s CPU")
    median_cpu = statistics.median(cpus)
    verdict = "meets" if median_cpu < TARGET_CPU_S else "misses"
    print(f"median: {statistics.median(walls):.2f} s wall, {median_cpu:.2f} s CPU: {verdict} the target of "
          f"{TARGET_CPU_S:g} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
