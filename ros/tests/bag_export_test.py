#!/usr/bin/env python3
"""`dwell export --bag`, end to end: short built-in runs exported and read back
with the rosbag Python API (python3-rosbag), every message compared with the
run's CSV files; and the refusals (not a run directory, a missing column, an
existing bag, an unwritable directory), each one line and a non-zero exit,
leaving no temporary file.

Values are compared exactly: the exporter parses each CSV cell to the double
that Python's float() gives and the bag holds it as that double. Only a yaw
goes through a quaternion (sin, cos, atan2), compared within 1e-12.

Usage: bag_export_test.py --dwell PATH/dwell   (CTest: ros/CMakeLists.txt)
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rosbag

DWELL = None
OFFSET_NS = 1_000_000_000  # --time-offset default: t = 0 at ROS time 1 s


def run(*args, check=True):
    p = subprocess.run([DWELL, *args], capture_output=True, text=True, timeout=120)
    if check and p.returncode != 0:
        raise AssertionError(f"dwell {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def stamp_ns(t_text):
    return OFFSET_NS + round(float(t_text) * 1e9)


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class BagExport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="dwell-bag-export-")
        cls.runs = {}
        for name, duration in (("ch4-reset", "5"), ("ch3-quadcopter", "2"), ("ch2-sim", "2")):
            d = os.path.join(cls.tmp, name)
            run("run", name, "--duration", duration, "-o", d, "--no-report", "-q")
            bag = os.path.join(cls.tmp, name + ".bag")
            p = run("export", "--bag", d, bag)
            cls.runs[name] = (d, bag, p)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def messages(self, bag_path):
        by_topic, headers = {}, {}
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, t, header in bag.read_messages(return_connection_header=True):
                by_topic.setdefault(topic, []).append((msg, t.to_nsec()))
                headers[topic] = header
        return by_topic, headers

    def check_run(self, name, state_fields, command_fields, command_frame):
        d, bag, p = self.runs[name]
        rows = read_csv(os.path.join(d, "timeseries.csv"))
        cycles = read_csv(os.path.join(d, "cycles.csv"))
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        n = summary["state_dim"]
        m = len([c for c in rows[0] if c.startswith("v_")])
        self.assertEqual(len(state_fields), n)
        self.assertEqual(len(command_fields), m)
        self.assertIn(f"{len(rows)} ticks of {name}", p.stdout)
        msgs, conns = self.messages(bag)

        per_tick = ["/dwell/true_pose", "/dwell/estimate", "/dwell/x_sigma", "/dwell/cmd_vel_stamped", "/dwell/status", "/tf"]
        for topic in per_tick:
            self.assertEqual(len(msgs[topic]), len(rows), topic)
        self.assertEqual(len(msgs["/dwell/cycles"]), len(cycles))
        self.assertEqual(len(msgs["/dwell/feedback_region"]), 1)
        self.assertEqual(len(msgs["/dwell/run_info"]), 1)
        self.assertEqual(conns["/dwell/feedback_region"].get("latching"), b"1")
        self.assertNotIn("latching", conns["/dwell/status"])

        axis = {"position.x": ("position", "x"), "position.y": ("position", "y"), "position.z": ("position", "z")}
        twist = {"linear.x": ("linear", "x"), "linear.y": ("linear", "y"), "linear.z": ("linear", "z"),
                 "angular.x": ("angular", "x"), "angular.y": ("angular", "y"), "angular.z": ("angular", "z")}
        for k, row in enumerate(rows):
            ns = stamp_ns(row["t"])
            for topic, prefix in (("/dwell/true_pose", "x"), ("/dwell/estimate", "x_hat"), ("/dwell/x_sigma", "x_sigma")):
                msg, t = msgs[topic][k]
                self.assertEqual(t, ns, topic)
                self.assertEqual(msg.header.stamp.to_nsec(), ns)
                self.assertEqual(msg.header.frame_id, "world")
                for i, field in enumerate(state_fields):
                    want = float(row[f"{prefix}_{i}"])
                    if field == "yaw":
                        got = yaw_of(msg.pose.orientation)
                        self.assertLess(abs(math.remainder(got - want, 2 * math.pi)), 1e-12, (topic, k, i))
                    else:
                        part, c = axis[field]
                        self.assertEqual(getattr(getattr(msg.pose, part), c), want, (topic, k, i))
            tf, t = msgs["/tf"][k]
            self.assertEqual(t, ns)
            self.assertEqual(tf.transforms[0].header.frame_id, "world")
            self.assertEqual(tf.transforms[0].child_frame_id, "base_link")
            self.assertEqual(tf.transforms[0].transform.translation.x, msgs["/dwell/true_pose"][k][0].pose.position.x)
            cmd, t = msgs["/dwell/cmd_vel_stamped"][k]
            self.assertEqual(t, ns)
            self.assertEqual(cmd.header.frame_id, command_frame)
            for j, field in enumerate(command_fields):
                part, c = twist[field]
                self.assertEqual(getattr(getattr(cmd.twist, part), c), float(row[f"v_{j}"]), (k, j))
            unused = set(twist) - set(command_fields)
            for field in unused:
                part, c = twist[field]
                self.assertEqual(getattr(getattr(cmd.twist, part), c), 0.0)
            status, t = msgs["/dwell/status"][k]
            self.assertEqual(t, ns)
            s = status.status[0]
            self.assertEqual(s.name, f"dwell: {name}")
            values = {kv.key: kv.value for kv in s.values}
            self.assertEqual(values["t_s"], row["t"])
            self.assertEqual(values["mode"], "u" if row["mode"] == "1" else "a")
            self.assertEqual(values["phase"], summary["phases"][int(row["phase"])])
            self.assertEqual(values["budget_kind"], summary["budget_kinds"][int(row["budget_kind"])])
            self.assertEqual(values["budget_left_s"], row["budget_left"])
            self.assertEqual(values["bounded_value"], row["bounded"])
            self.assertEqual(values["worst_case_bound"], row["bound"])
            self.assertEqual(float(values["upper_bound"]), summary["upper_bound"])
            self.assertEqual(values["cycle"], row["cycle"])
            for col in ("inside", "e", "e_hat", "e_tilde", "V"):
                self.assertEqual(values[col], row[col], col)
            # The level as dwell_node's: ERROR over the bound or late, WARN denied, else OK.
            denied = row["mode"] == "1"
            late = values["budget_kind"] == "max_dwell_left" and float(row["budget_left"]) < 0
            over = denied and float(row["bound"]) > summary["upper_bound"]
            self.assertEqual(s.level, 2 if over or late else 1 if denied else 0, k)
        # Cycles: their rows, stamped at their last event.
        for (msg, t), row in zip(msgs["/dwell/cycles"], cycles):
            values = {kv.key: kv.value for kv in msg.status[0].values}
            self.assertEqual(values, dict(row))
            last = max(float(row[c]) for c in ("inside_start_s", "exit_s", "entry_s") if float(row[c]) >= 0)
            self.assertEqual(t, stamp_ns(repr(last)))
        info = {kv.key: kv.value for kv in msgs["/dwell/run_info"][0][0].status[0].values}
        self.assertEqual(info["scenario"], name)
        self.assertEqual(info["design"], summary["design"])
        self.assertEqual(info["seed"], str(summary["seed"]))
        return msgs, summary, p

    def test_ch4_reset_matches_csv(self):
        msgs, summary, _ = self.check_run("ch4-reset", ["position.x", "position.y", "position.z"],
                                          ["linear.x", "linear.y", "linear.z"], "world")
        # The disc r = 1 m at (0, 0) on components [0, 1]: its circle at z = 0.
        markers = msgs["/dwell/feedback_region"][0][0].markers
        self.assertEqual(len(markers), 1)
        mk = markers[0]
        self.assertEqual((mk.ns, mk.type, mk.header.frame_id), ("feedback_region", 4, "world"))  # 4: LINE_STRIP
        self.assertEqual(len(mk.points), 73)
        for pt in mk.points:
            self.assertAlmostEqual(math.hypot(pt.x, pt.y), summary["region"]["geometry"]["radius"], places=12)
            self.assertEqual(pt.z, 0.0)
        self.assertEqual((mk.points[0].x, mk.points[0].y), (mk.points[-1].x, mk.points[-1].y))
        # The run leaves F within 5 s: some statuses are mode u, with WARN at least.
        levels = {m.status[0].level for m, _ in msgs["/dwell/status"]}
        modes = {kv.value for m, _ in msgs["/dwell/status"] for kv in m.status[0].values if kv.key == "mode"}
        self.assertEqual(modes, {"a", "u"})
        self.assertIn(1, levels)

    def test_ch3_quadcopter_yaw_through_quaternion(self):
        self.check_run("ch3-quadcopter", ["position.x", "position.y", "position.z", "yaw"],
                       ["linear.x", "linear.y", "linear.z", "angular.z"], "world")

    def test_ch2_unicycle_pose_and_body_frame_command(self):
        msgs, _, p = self.check_run("ch2-sim", ["position.x", "position.y", "yaw"], ["linear.x", "angular.z"],
                                    "base_link")
        markers = msgs["/dwell/feedback_region"][0][0].markers
        self.assertEqual([(mk.ns, mk.type) for mk in markers], [("landmark", 2)])  # 2: SPHERE
        self.assertIn("note: the feedback region is the camera's view of the landmark", p.stderr)

    def assert_refused(self, p, fragment):
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("dwell: error: "), lines[0])
        self.assertIn(fragment, lines[0])

    def no_temporary_files(self, directory):
        self.assertEqual([f for f in os.listdir(directory) if ".tmp-" in f], [])

    def test_existing_bag_refused_unless_forced(self):
        d, bag, _ = self.runs["ch4-reset"]
        out = os.path.join(self.tmp, "again.bag")
        with open(out, "w") as f:
            f.write("keep me")
        self.assert_refused(run("export", "--bag", d, out, check=False), "exists; expected a new file (--force")
        with open(out) as f:
            self.assertEqual(f.read(), "keep me")
        run("export", "--bag", d, out, "--force")
        with open(out, "rb") as f, open(bag, "rb") as g:
            self.assertEqual(f.read(), g.read())  # the same run gives the same bytes
        self.no_temporary_files(self.tmp)

    def test_not_a_run_directory(self):
        out = os.path.join(self.tmp, "x.bag")
        self.assert_refused(run("export", "--bag", os.path.join(self.tmp, "none"), out, check=False),
                            "is not a run directory: no such directory")
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        self.assert_refused(run("export", "--bag", empty, out, check=False), "is not a run directory: no summary.json")
        self.assertFalse(os.path.exists(out))

    def test_missing_column(self):
        d, _, _ = self.runs["ch4-reset"]
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(d, broken, dirs_exist_ok=True)
        rows = read_csv(os.path.join(d, "timeseries.csv"))
        columns = [c for c in rows[0] if c != "x_hat_1"]
        with open(os.path.join(broken, "timeseries.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, columns, extrasaction="ignore", lineterminator="\n")
            w.writeheader()
            w.writerows(rows)
        out = os.path.join(self.tmp, "broken.bag")
        self.assert_refused(run("export", "--bag", broken, out, check=False), "no column 'x_hat_1'")
        # A malformed row is named by its line, and nothing is left behind.
        with open(os.path.join(d, "timeseries.csv")) as f:
            lines = f.read().splitlines()
        lines[3] = lines[3].rsplit(",", 1)[0]
        with open(os.path.join(broken, "timeseries.csv"), "w") as f:
            f.write("\n".join(lines) + "\n")
        self.assert_refused(run("export", "--bag", broken, out, check=False), "timeseries.csv' line 4:")
        self.assertFalse(os.path.exists(out))
        self.no_temporary_files(self.tmp)

    def test_unwritable_path(self):
        d, _, _ = self.runs["ch4-reset"]
        self.assert_refused(run("export", "--bag", d, os.path.join(self.tmp, "no", "dir", "x.bag"), check=False),
                            "does not exist")
        self.assert_refused(run("export", "--bag", d, self.tmp, check=False), "is a directory")
        self.assert_refused(run("export", "--bag", d, "/proc/dwell-test.bag", check=False), "cannot write")

    def test_bad_field_list(self):
        d, _, _ = self.runs["ch4-reset"]
        self.assert_refused(run("export", "--bag", d, os.path.join(self.tmp, "f.bag"), "--state-fields", "yaw,yaw,x",
                                check=False), "--state-fields")

    def test_no_format(self):
        d, _, _ = self.runs["ch4-reset"]
        p = run("export", d, os.path.join(self.tmp, "f.bag"), check=False)
        self.assert_refused(p, "expected --bag")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--dwell", required=True)
    args, rest = parser.parse_known_args()
    DWELL = args.dwell
    unittest.main(argv=[sys.argv[0], *rest], verbosity=1)
