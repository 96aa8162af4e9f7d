#!/usr/bin/python3
"""dwell_node's latency from pose receipt to command publish, in a closed loop
over a real ROS 1 master on 127.0.0.1 (a benchmark: run it by hand on an idle
machine, not in CI; ros/README.md has the figures).

    latency_bench.py --node dwell_node --sim dwell_sim_node --dwell dwell [--case ch3-quadcopter]

It runs the closed loop of tests/closed_loop_test.py (master, dwell_node with
~latency_report, dwell_sim_node in lockstep) and prints dwell_node's line:
the median, p99 and maximum wall time from a pose's callback (at the tick that
takes it) to the return of the publish of the command computed from it, over
every tick that took a pose; and the load average when it ran.
"""

import argparse
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
import closed_loop_test  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--node", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--dwell", required=True)
    ap.add_argument("--case", default="ch3-quadcopter", choices=sorted(closed_loop_test.CASES))
    ap.add_argument("--timeout", type=float, default=600.0)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="dwell-ros-latency-")
    try:
        load_before = os.getloadavg()
        closed_loop_test.run_loop(args.case, args, tmp, node_params={"latency_report": True})
        load_after = os.getloadavg()
        with open(os.path.join(tmp, "node.log")) as f:
            lines = [l.strip() for l in f if "latency" in l]
        if not lines:
            print(f"latency_bench: dwell_node printed no latency line (logs in {tmp})", file=sys.stderr)
            return 1
        print(lines[-1])
        print(f"load average (1, 5, 15 min): before {load_before[0]:.2f} {load_before[1]:.2f} {load_before[2]:.2f}, "
              f"after {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f}; {os.cpu_count()} cores")
    except closed_loop_test.Failure as e:
        print(f"latency_bench: FAILED: {e} (logs in {tmp})", file=sys.stderr)
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
