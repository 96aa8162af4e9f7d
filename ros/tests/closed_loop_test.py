#!/usr/bin/python3
"""Closed loops over a real ROS 1 master on 127.0.0.1 (registered with CTest by ros/CMakeLists.txt).

    closed_loop_test.py CASE --node dwell_node --sim dwell_sim_node --dwell dwell

CASE is ch4-reset or ch3-quadcopter (120 simulated s each), pose-loss
(ch4-reset whose pose stream stops at 30 s), or odometry (ch3-quadcopter for
30 s with noisy odometry from the world, taken by the node on /odom). The driver starts
`rosmaster --core -p PORT` on a free port of 127.0.0.1 with its own ROS_HOME,
sets /use_sim_time, starts dwell_node and dwell_sim_node, records the node's
status (/dwell/status) and the world's true state (/true_pose) with rospy,
and tears everything down (process groups, SIGTERM then SIGKILL) even when a
check fails. It then runs `dwell run` on the same scenario and seed and checks:

  - every tick of the run has a status, with its t_s on the tick grid, and no
    command was missed by the lockstep world and no pose was late or refused;
  - the loop's own promises: at least the cycles `dwell run` completes, no
    bound violation outside F (the true ||e|| <= e_M or V <= V_M, computed
    from the true state and the node's x_hat, x_sigma as the simulator
    does), the threshold met at every exit (chapter 3), ch4-reset's maximum
    dwell 18.00 s at every excursion;
  - agreement with `dwell run`: mode and cycle equal at every tick, x, x_hat,
    x_sigma and the command within TOLERANCE (see below);
  - pose-loss: within the feedback timeout of the last pose the node is in
    mode u, its estimate follows the predictor (x_hat advances by the command
    times the period: a single integrator without drift), and its budget
    (max_dwell_left) counts down by one period per tick, into lateness.

TOLERANCE. In lockstep the world publishes tick k's pose before tick k's
clock and waits for the command stamped k, and the node drains its pose queue
at each tick, so every pose is used at the tick it was taken (checked:
poses_late = 0) and each command is applied over exactly its period (checked:
0 missed). Stamps are integer nanoseconds on the tick grid and the supervisor's
time is k T (SupervisorTime), positions and commands travel as float64. So the
loop computes dwell run's bits (ros_bridge_test checks that without a master),
except where a value goes through a conversion: the yaw of ch3-quadcopter travels as a quaternion, atan2(2 s c,
1 - 2 s^2) of (s, c) = (sin, cos)(yaw/2), exact to a few ulp (<= 1e-15 rad
for |yaw| < 1). Such a perturbation enters a loop whose error dynamics are
stable (gains 0.4, 0.6): it is not amplified beyond a small factor over a
run. A tolerance of 1e-9 (m, m/s) is a million times that and a million
times smaller than one tick of motion (0.3 m/s x 0.01 s = 3e-3 m): a pose
used one tick late, or a command held one tick too long, would show. What
is compared is dwell run's timeseries.csv, whose values carry 12 significant
digits: for values below 10 that is a rounding of at most 5e-11, also well
inside the tolerance (the largest difference seen is that rounding, 5e-12).
"""

import argparse
import csv
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

TOLERANCE = 1e-9

CASES = {
    "ch4-reset": dict(scenario="ch4-reset", duration=120.0, pose_off_after=-1.0),
    "ch3-quadcopter": dict(scenario="ch3-quadcopter", duration=120.0, pose_off_after=-1.0),
    "pose-loss": dict(scenario="ch4-reset", duration=60.0, pose_off_after=30.0),
    # §3.7's velocity feed-forward: dwell_sim_node publishes the noisy odometry
    # (its own stream, as the simulator draws it), dwell_node takes it on /odom.
    "odometry": dict(scenario="ch3-quadcopter", duration=30.0, pose_off_after=-1.0, min_cycles=1,
                     overrides=["odometry.enabled=true", "odometry.noise_std=0.01"],
                     node_params={"odometry_topic": "/odom"}),
}


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(cmd, env, log_path):
    log = open(log_path, "wb")
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def stop(proc):
    if proc is None or proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, 5), (signal.SIGTERM, 3), (signal.SIGKILL, 3)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def values_of(status_msg):
    return {kv.key: kv.value for kv in status_msg.status[0].values}


def vec(text):
    return [float(v) for v in text.split()]


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def truth_state(msg, dim):
    p = msg.pose.position
    return [p.x, p.y, p.z, yaw_of(msg.pose.orientation)][:dim]


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_loop(case, args, tmp, node_params=None):
    """Runs master + both nodes; returns (statuses, truths, sim output).
    node_params: further private parameters of dwell_node (name: value)."""
    procs = {}
    try:
        # A free port can be taken by another process between our probe and rosmaster's bind
        # (ctest runs two loops at once): a master that exits at once is retried on another port.
        for attempt in range(3):
            port = free_port()
            env = dict(os.environ)
            env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOME=tmp,
                       ROS_LOG_DIR=os.path.join(tmp, "log"))
            env.pop("ROS_HOSTNAME", None)
            os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR")})
            os.environ.pop("ROS_HOSTNAME", None)
            procs["master"] = start(["rosmaster", "--core", "-p", str(port)], env, os.path.join(tmp, "master.log"))
            import rosgraph
            master = rosgraph.Master("/closed_loop_test")
            deadline = time.monotonic() + 30
            while procs["master"].poll() is None:
                try:
                    master.getPid()
                    break
                except Exception:
                    check(time.monotonic() < deadline, "rosmaster did not come up in 30 s")
                    time.sleep(0.1)
            if procs["master"].poll() is None:
                break
            check(attempt < 2, "rosmaster exited three times: " + open(os.path.join(tmp, "master.log")).read())
        c = CASES[case]
        master.setParam("/use_sim_time", True)
        master.setParam("/dwell_node/scenario", c["scenario"])
        master.setParam("/dwell_node/queue_size", 100000)
        # A pose due at a tick (the sensor measured one period ago) is waited for, up to 0.2 s
        # wall: in lockstep it was sent before the tick's clock but on another connection.
        master.setParam("/dwell_node/lockstep_pose_wait_s", 0.2)
        for name, value in (node_params or {}).items():
            master.setParam(f"/dwell_node/{name}", value)
        master.setParam("/dwell_sim_node/scenario", c["scenario"])
        master.setParam("/dwell_sim_node/set", [f"duration_s={c['duration']}", *c.get("overrides", [])])
        if c.get("overrides"):
            master.setParam("/dwell_node/set", list(c["overrides"]))
        for name, value in c.get("node_params", {}).items():
            master.setParam(f"/dwell_node/{name}", value)
        master.setParam("/dwell_sim_node/pose_off_after_s", c["pose_off_after"])
        master.setParam("/dwell_sim_node/pose_lead_s", 0.002)  # twice the default: ctest runs two loops at once

        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped
        rospy.init_node("closed_loop_test", anonymous=False, disable_signals=True)
        statuses, truths = [], []
        status_sub = rospy.Subscriber("/dwell/status", DiagnosticArray, statuses.append, queue_size=None,
                                      tcp_nodelay=True)
        truth_sub = rospy.Subscriber("/true_pose", PoseStamped, truths.append, queue_size=None, tcp_nodelay=True)
        master.setParam("/dwell_sim_node/truth_subscribers", 1)  # the world waits for this recorder

        procs["node"] = start([args.node], env, os.path.join(tmp, "node.log"))
        # The recorder must be connected before the world starts the clock.
        deadline = time.monotonic() + 30
        while not any(t == "/dwell/status" for t, _ in master.getPublishedTopics("")):
            check(time.monotonic() < deadline, "dwell_node did not advertise /dwell/status: " +
                  open(os.path.join(tmp, "node.log")).read())
            check(procs["node"].poll() is None, "dwell_node exited: " + open(os.path.join(tmp, "node.log")).read())
            time.sleep(0.1)
        # The recorder must be connected to the node's status before the world starts the clock
        # (a fixed sleep lost the first statuses on a loaded machine); the world itself waits for
        # the recorder of /true_pose (~truth_subscribers).
        deadline = time.monotonic() + 60
        while status_sub.get_num_connections() == 0:
            check(time.monotonic() < deadline, "the recorder did not connect to /dwell/status in 60 s")
            time.sleep(0.05)
        procs["sim"] = start([args.sim], env, os.path.join(tmp, "sim.log"))
        started = time.monotonic()
        try:
            procs["sim"].wait(timeout=args.timeout)
        except subprocess.TimeoutExpired:
            raise Failure(f"dwell_sim_node did not finish in {args.timeout} s")
        wall = time.monotonic() - started
        sim_out = open(os.path.join(tmp, "sim.log")).read()
        check(procs["sim"].returncode == 0, f"dwell_sim_node exited {procs['sim'].returncode}: {sim_out}")
        # The last tick's status may still be on its way.
        ticks = int(round(c["duration"] / 0.01)) + 1
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            running = [s for s in statuses if values_of(s).get("mode") != "none"]
            if len(running) >= ticks and len(truths) >= ticks:
                break
            time.sleep(0.1)
        print(f"closed loop {case}: {wall:.1f} s wall; {sim_out.strip().splitlines()[-1] if sim_out.strip() else ''}")
        return list(statuses), list(truths), sim_out
    finally:
        for name in ("sim", "node", "master"):
            stop(procs.get(name))
        try:
            import rospy
            rospy.signal_shutdown("done")
        except Exception:
            pass


def analyse(case, statuses, truths, sim_out, args, tmp):
    c = CASES[case]
    dim = 4 if c["scenario"] == "ch3-quadcopter" else 3
    period = 0.01
    ticks = int(round(c["duration"] / period)) + 1
    check(" 0 commands missed" in sim_out, "the lockstep world missed commands: " + sim_out)
    running = [values_of(s) for s in statuses if values_of(s).get("mode") != "none"]
    with open(os.path.join(tmp, "status.csv"), "w", newline="") as f:  # kept with the logs on a failure
        w = csv.DictWriter(f, fieldnames=list(running[0].keys()) if running else ["t_s"])
        w.writeheader()
        w.writerows(running)
    check(len(running) == ticks, f"{len(running)} statuses of a running supervisor; expected one per tick, {ticks}")
    for k, v in enumerate(running):
        check(float(v["t_s"]) == k * period, f"status {k} at t = {v['t_s']}; expected {k * period!r}")
    first_stamp = next(s.header.stamp.to_nsec() for s in statuses if values_of(s).get("mode") != "none")
    truth = {m.header.stamp.to_nsec(): truth_state(m, dim) for m in truths}
    check(len(truth) >= ticks, f"{len(truth)} true states recorded; expected {ticks}")
    last = running[-1]
    refused = sum(int(last[k]) for k in ("poses_not_finite", "poses_out_of_order", "poses_stale",
                                         "poses_outside_region", "poses_wrong_frame"))
    check(refused == 0, f"{refused} poses refused; expected 0 from the simulated sensor")
    check(int(last["poses_late"]) == 0, f"{last['poses_late']} poses late; expected 0 in lockstep (a pose that "
          "reached dwell_node after the clock of its tick: raise dwell_sim_node's ~pose_lead_s on a loaded machine)")

    # dwell run of the same scenario and seed.
    run_dir = os.path.join(tmp, "run")
    sets = [a for o in c.get("overrides", []) for a in ("--set", o)]
    subprocess.run([args.dwell, "run", c["scenario"], "--duration", str(c["duration"]), "-o", run_dir,
                    "--no-report", "-q", *sets], check=True, stdout=subprocess.DEVNULL)
    rows = read_csv(os.path.join(run_dir, "timeseries.csv"))
    check(len(rows) == ticks, f"dwell run wrote {len(rows)} rows; expected {ticks}")

    if case == "pose-loss":
        return analyse_pose_loss(c, running, rows, period)

    worst = 0.0
    upper = float(last["upper_bound"])
    threshold = float(last["threshold"])
    lyapunov = c["scenario"] == "ch3-quadcopter"
    bound_violations = 0
    exits = 0
    for k, v in enumerate(running):
        x = truth[first_stamp + k * 10_000_000]
        x_hat, x_sigma, command = vec(v["x_hat"]), vec(v["x_sigma"]), vec(v["command"])
        e, e_hat, e_tilde = dist(x, x_sigma), dist(x_hat, x_sigma), dist(x, x_hat)
        V = 0.5 * (e_hat ** 2 + e_tilde ** 2)  # (3-13)-(3-15), as sim::CalcTrueErrors
        outside = math.hypot(x[0], x[1]) > 1.0
        if outside and (V if lyapunov else e) > upper:
            bound_violations += 1
        if v["excursion_began"] == "1":
            exits += 1
            if lyapunov:
                check(V <= threshold, f"t = {v['t_s']}: V = {V} at the exit; expected <= V_T = {threshold}")
            else:
                check(abs(float(v["max_dwell_s"]) - 18.0) < 1e-9,
                      f"t = {v['t_s']}: max dwell {v['max_dwell_s']} s; expected 18.00 s (Remark 4.2)")
        row = rows[k]
        check(v["mode"] == row["mode"] or (v["mode"], row["mode"]) in (("a", "0"), ("u", "1")),
              f"t = {v['t_s']}: mode {v['mode']}, dwell run {row['mode']}")
        check(int(v["cycle"]) == int(float(row["cycle"])), f"t = {v['t_s']}: cycle {v['cycle']}, dwell run {row['cycle']}")
        for name, got in (("x", x), ("x_hat", x_hat), ("x_sigma", x_sigma), ("v", command)):
            for i, g in enumerate(got):
                d = abs(g - float(row[f"{name}_{i}"]))
                worst = max(worst, d)
                check(d <= TOLERANCE, f"t = {v['t_s']}: {name}_{i} = {g!r}, dwell run {row[name + '_' + str(i)]}")
    cycles_run = int(float(rows[-1]["cycle"]))
    check(int(last["cycle"]) >= cycles_run, f"{last['cycle']} cycles; expected at least {cycles_run}")
    min_cycles = c.get("min_cycles", 5)
    check(cycles_run >= min_cycles, f"dwell run completed {cycles_run} cycles in {c['duration']} s; expected >= {min_cycles}")
    if c.get("overrides"):  # the odometry case: every tick from the second had its odometry, none refused
        check(f" {ticks - 1} odometry," in sim_out, f"expected {ticks - 1} odometry messages: " + sim_out)
        check(int(last["rejected_odometry"]) == 0, f"{last['rejected_odometry']} odometry refused; expected 0")
    check(bound_violations == 0, f"{bound_violations} ticks outside F above the bound {upper}")
    check(exits == int(last["cycle"]), f"{exits} excursions began; expected {last['cycle']}")
    print(f"closed loop {case}: {ticks} ticks, {last['cycle']} cycles, 0 bound violations, "
          f"largest difference from dwell run {worst:.3g}")


def analyse_pose_loss(c, running, rows, period):
    off = c["pose_off_after"]
    k_off = int(round(off / period))
    # The last pose is at the last sensor tick before `off`; within the timeout (1.5 periods) mode u.
    k_u = k_off + 2
    budgets = []
    for k in range(k_u, len(running)):
        v = running[k]
        check(v["mode"] == "u", f"t = {v['t_s']}: mode {v['mode']} after the pose stream stopped at {off} s; expected u")
        check(v["budget_kind"] == "max_dwell_left", f"t = {v['t_s']}: budget {v['budget_kind']}; expected max_dwell_left")
        budgets.append(float(v["budget_left_s"]))
        if k > k_u:
            prev = running[k - 1]
            x0, x1, u = vec(prev["x_hat"]), vec(v["x_hat"]), vec(prev["command"])
            for i in range(len(x0)):  # the predictor of a single integrator: x_hat += v T
                check(abs(x1[i] - (x0[i] + period * u[i])) < 1e-9,
                      f"t = {v['t_s']}: x_hat_{i} = {x1[i]}; expected the prediction {x0[i] + period * u[i]}")
    for a, b in zip(budgets, budgets[1:]):
        check(abs((a - b) - period) < 1e-9, f"budget left {a} then {b}; expected to count down by {period} s")
    check(budgets[-1] < 0.0 and running[-1]["late"] == "1" and running[-1]["return_now"] == "1",
          f"budget left {budgets[-1]} s at the end; expected late (< 0) and return_now = 1")
    print(f"closed loop pose-loss: mode u from t = {running[k_u]['t_s']} s, budget {budgets[0]:.2f} s -> "
          f"{budgets[-1]:.2f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--node", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--dwell", required=True)
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--keep", action="store_true", help="keep the temporary directory (logs)")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix=f"dwell-ros-{args.case}-")
    try:
        statuses, truths, sim_out = run_loop(args.case, args, tmp)
        analyse(args.case, statuses, truths, sim_out, args, tmp)
    except Failure as e:
        print(f"closed_loop_test {args.case}: FAILED: {e} (logs in {tmp})", file=sys.stderr)
        args.keep = True
        return 1
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
