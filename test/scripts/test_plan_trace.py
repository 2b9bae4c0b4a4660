"""Tests of scripts/plan_trace.py (one line per change of plan in a run's frames.csv) on a synthetic run.

Run from the repository root:  /usr/bin/python3 -m unittest discover -s test/scripts
The run drives 0.1 m a frame; its plan heads for (5, 0) until frame 3, for (5, 0.3) (a move under the 0.5 m jump)
until frame 5, for (0, 5) from frame 5, is empty at frames 7 and 8, and backtraces from frame 9.
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "plan_trace.py")
HEADER = ["frame", "true_x", "true_y", "true_yaw", "step_m", "mode", "plan_x", "plan_y", "plan_waypoints"]


def plan(frame):
    if frame < 3:
        return "explore", "5", "0", 4
    if frame < 5:
        return "explore", "5", "0.3", 4
    if frame < 7:
        return "explore", "0", "5", 6
    if frame < 9:
        return "none", "", "", 0
    return "backtrace", "0", "5", 3


class PlanTraceTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="plan_trace_test_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, header=HEADER):
        with open(os.path.join(self.dir, "frames.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for i in range(12):
                mode, x, y, n = plan(i)
                row = {"frame": i, "true_x": 0.1 * i, "true_y": 0.0, "true_yaw": 0.0, "step_m": 0.1, "mode": mode,
                       "plan_x": x, "plan_y": y, "plan_waypoints": n}
                w.writerow([row[c] for c in header])

    def run_trace(self, *args):
        p = subprocess.run([sys.executable, SCRIPT, self.dir, *args], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    def frames_shown(self, out):
        return [int(line.split("|")[1]) for line in out.splitlines() if line.startswith("| ") and line[2].isdigit()]

    def test_one_line_per_change_of_plan(self):
        self.write()
        code, out, err = self.run_trace()
        self.assertEqual(code, 0, err)
        self.assertEqual(self.frames_shown(out), [0, 5, 7, 9])
        self.assertIn("| 5 | 0.50 | 0.00 | 0.00 | 0.5 | explore | 0.00, 5.00 | 6 |", out)  # 0.5 m driven before it
        self.assertIn("| 7 | 0.70 | 0.00 | 0.00 | 0.7 | none | - | 0 |", out)
        self.assertIn("4 decisions, 2 frames without a plan, 1.2 m driven", out)

    def test_a_smaller_jump_shows_the_small_move_and_a_range_clips(self):
        self.write()
        code, out, _ = self.run_trace("--jump", "0.2")
        self.assertEqual(self.frames_shown(out), [0, 3, 5, 7, 9])
        code, out, _ = self.run_trace("--from", "4", "--to", "8")
        self.assertEqual(code, 0)
        self.assertEqual(self.frames_shown(out), [4, 5, 7])
        self.assertIn("3 decisions, 2 frames without a plan, 0.9 m driven", out)

    def test_a_missing_column_or_file_exits_two_naming_it(self):
        self.write(header=[c for c in HEADER if c != "plan_x"])
        code, _, err = self.run_trace()
        self.assertEqual(code, 2)
        self.assertIn("no column plan_x", err)
        os.remove(os.path.join(self.dir, "frames.csv"))
        code, _, err = self.run_trace()
        self.assertEqual(code, 2)
        self.assertIn("frames.csv", err)


if __name__ == "__main__":
    unittest.main()
