#!/usr/bin/env python3
"""Where a planner headed, decision by decision: one line per change of plan in a run's frames.csv.

Usage: scripts/plan_trace.py RUN_DIR [--from FRAME] [--to FRAME] [--jump METRES]

RUN_DIR is a `hitmap navigate` output folder (or a bench run's seed_<n>/ folder). A line is printed at the first frame
and wherever the mode changes, the plan becomes empty or non-empty, or the plan's end (frames.csv plan_x, plan_y: its
last waypoint, in the odometry frame) moves more than --jump metres (default 0.5) from the end last printed: the
frontier a planner chose, when it gave it up for another, and how far the robot had driven by then. Exit 2 on a
missing file or column.
"""
import argparse
import csv
import math
import os
import sys

COLUMNS = ["frame", "true_x", "true_y", "true_yaw", "step_m", "mode", "plan_x", "plan_y", "plan_waypoints"]


def number(text):
    return float(text) if text != "" else math.nan


def decisions(rows, first, last, jump_m):
    """The rows (dicts of frames.csv) where the plan changes, each with the metres driven before it."""
    out = []
    driven = 0.0
    shown = None  # (mode, planned, end x, end y) of the last line
    for row in rows:
        frame = int(row["frame"])
        if frame > last:
            break
        end = (number(row["plan_x"]), number(row["plan_y"]))
        planned = int(row["plan_waypoints"]) > 0
        if frame >= first:
            changed = (shown is None or row["mode"] != shown[0] or planned != shown[1] or
                       (planned and math.hypot(end[0] - shown[2], end[1] - shown[3]) > jump_m))
            if changed:
                out.append((row, driven))
                shown = (row["mode"], planned, end[0], end[1])
        step = number(row["step_m"])
        if math.isfinite(step):
            driven += step
    return out, driven


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--from", dest="first", type=int, default=0, help="first frame shown")
    parser.add_argument("--to", dest="last", type=int, default=sys.maxsize, help="last frame shown")
    parser.add_argument("--jump", type=float, default=0.5, help="a plan end moving farther is a new decision (m)")
    args = parser.parse_args(argv)
    path = os.path.join(args.run_dir, "frames.csv")
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                print(f"plan_trace: {path}: no column {', '.join(missing)} (a frames.csv before stop 24 has no plan_x)",
                      file=sys.stderr)
                return 2
            rows = list(reader)
    except OSError as e:
        print(f"plan_trace: {path}: {e.strerror}", file=sys.stderr)
        return 2
    found, driven = decisions(rows, args.first, args.last, args.jump)
    print("| frame | x | y | yaw | driven m | mode | plan end | waypoints |")
    print("|---|---|---|---|---|---|---|---|")
    for row, before in found:
        planned = int(row["plan_waypoints"]) > 0
        end = f"{number(row['plan_x']):.2f}, {number(row['plan_y']):.2f}" if planned else "-"
        print(f"| {row['frame']} | {number(row['true_x']):.2f} | {number(row['true_y']):.2f} | "
              f"{number(row['true_yaw']):.2f} | {before:.1f} | {row['mode']} | {end} | {row['plan_waypoints']} |")
    empty = sum(1 for r in rows if args.first <= int(r["frame"]) <= args.last and int(r["plan_waypoints"]) == 0)
    print(f"{len(found)} decisions, {empty} frames without a plan, {driven:.1f} m driven up to the last frame shown")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
