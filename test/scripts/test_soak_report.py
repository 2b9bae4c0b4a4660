"""Tests of scripts/soak_report.py (the soak's checks, issue 7) on synthetic runs.

Run from the repository root:  /usr/bin/python3 -m unittest discover -s test/scripts
A synthetic patrol drives to and fro along a 60 m line, so the explored area stops growing after its first pass;
the test chooses the bytes of each frame, so it knows which checks must fail.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "soak_report.py")
ACTIVE = ["elevation_bytes", "traversability_bytes", "inflation_bytes", "frontiers_bytes", "occupancy_bytes",
          "roadmap_bytes", "local_area_bytes"]
FRAMES = 1000


def patrol_x(frame):
    """To and fro along x in [0, 60], 0.5 m a frame: the first 120 frames see the whole line."""
    k = frame % 240
    return 0.5 * k if k < 120 else 0.5 * (240 - k)


class SoakReportTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="soak_report_test_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, active, stored, termination="timeout", collisions=0):
        """active(frame), stored(frame): the bytes of each frame (stored goes to topology_bytes, seen_bytes 0)."""
        with open(os.path.join(self.dir, "frames.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["frame", "true_x", "true_y", "total_ms", "topology_bytes", "seen_bytes"] + ACTIVE)
            for i in range(FRAMES):
                w.writerow([i, patrol_x(i), 0.0, 1.0, stored(i), 0] + [active(i)] + [0] * (len(ACTIVE) - 1))
        summary = {"termination": termination, "frames": FRAMES, "path_length_m": 500.0, "waypoints_reached": 8,
                   "loops_accepted": 10, "loops_rejected": 0, "collisions": collisions, "real_time_factor": 300.0}
        with open(os.path.join(self.dir, "summary.json"), "w") as f:
            json.dump(summary, f)

    def run_report(self):
        p = subprocess.run([sys.executable, SCRIPT, self.dir], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr

    def test_level_memory_passes(self):
        # Stored bytes rise while the first pass explores, then stay level: 1.0x over the second half.
        self.write(active=lambda i: 1000, stored=lambda i: 100 * min(i, 120))
        code, out = self.run_report()
        self.assertEqual(code, 0, out)
        self.assertIn("fifth to last: 12000 -> 12000 (1.00x; explored area 1.00x)", out)

    def test_stored_growing_with_the_driving_fails(self):
        # The area is the same from frame 120 on; stored bytes keep growing with every frame.
        self.write(active=lambda i: 1000, stored=lambda i: 1000 + 10 * i)
        code, out = self.run_report()
        self.assertEqual(code, 1, out)
        self.assertIn("stored memory grew faster than the explored area over the second half", out)

    def test_stored_growth_within_a_tenth_of_the_area_passes(self):
        # 5% over the second half, under the 1.1x allowance.
        self.write(active=lambda i: 1000, stored=lambda i: 20000 if i < 500 else 21000)
        code, out = self.run_report()
        self.assertEqual(code, 0, out)

    def test_active_memory_growth_fails(self):
        self.write(active=lambda i: 1000 + 2 * i, stored=lambda i: 5000)
        code, out = self.run_report()
        self.assertEqual(code, 1, out)
        self.assertIn("active memory grew", out)

    def test_collision_fails(self):
        self.write(active=lambda i: 1000, stored=lambda i: 5000, termination="collision", collisions=1)
        code, _ = self.run_report()
        self.assertEqual(code, 1)

    def test_missing_summary_fails_naming_the_folder(self):
        self.write(active=lambda i: 1000, stored=lambda i: 5000)
        os.remove(os.path.join(self.dir, "summary.json"))
        code, out = self.run_report()
        self.assertEqual(code, 1)
        self.assertIn(self.dir, out)


if __name__ == "__main__":
    unittest.main()
