#!/usr/bin/env python3
"""The soak run's report (scripts/soak.sh): termination and collisions, waypoints (laps), loops, and per tenth of the
run the active and stored bytes, the frame time and the explored area (1 m cells within the 5 m sensor range of
the true path). Exit 1 when the run crashed (no summary), collided, its active memory in the last tenth exceeds
1.5x that of the second tenth, or its stored memory grew faster than the explored area over the second half of the
run (more than 1.1x the area's growth from the fifth tenth to the last: retiring covered submaps starts a lap and
120 m of travel after the first pass, so the first half holds the growth to the patrol's size).

  /usr/bin/python3 scripts/soak_report.py DIR
"""
import csv
import json
import math
import os
import sys


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    d = argv[1]
    try:
        summary = json.load(open(os.path.join(d, "summary.json")))
        rows = list(csv.DictReader(open(os.path.join(d, "frames.csv"))))
    except (OSError, ValueError) as e:
        print(f"soak_report.py: {d}: {e}", file=sys.stderr)
        return 1
    n = len(rows)
    print(f"termination {summary['termination']}, {summary['frames']} frames, {summary['path_length_m']:.0f} m, "
          f"{summary.get('waypoints_reached', 0)} waypoints, loops {summary['loops_accepted']} accepted / "
          f"{summary['loops_rejected']} rejected, collisions {summary['collisions']}, "
          f"{summary['real_time_factor']:.0f}x real time")
    seen = set()
    r = 5
    print("| tenth | frames to | explored m2 | active bytes | stored bytes | stored bytes per explored m2 | frame ms p50 |")
    print("|---|---|---|---|---|---|---|")
    tenths = []
    stored_tenths = []  # (stored bytes, explored m2)
    last_rows = []  # each tenth's last frame
    for t in range(10):
        part = rows[t * n // 10:(t + 1) * n // 10]
        for row in part:
            if not row["true_x"]:
                continue
            x, y = float(row["true_x"]), float(row["true_y"])
            for dx in range(-r, r + 1):
                for dy in range(-r, r + 1):
                    if dx * dx + dy * dy <= r * r:
                        seen.add((math.floor(x) + dx, math.floor(y) + dy))
        if not part:
            continue
        last = part[-1]
        active = sum(int(last[k]) for k in ("elevation_bytes", "traversability_bytes", "inflation_bytes",
                                             "frontiers_bytes", "occupancy_bytes", "roadmap_bytes", "local_area_bytes"))
        stored = int(last["topology_bytes"]) + int(last["seen_bytes"])  # HiTMapMemory: what grows with the area
        ms = sorted(float(p["total_ms"]) for p in part)
        tenths.append(active)
        last_rows.append(last)
        stored_tenths.append((stored, len(seen)))
        print(f"| {t + 1} | {last['frame']} | {len(seen)} | {active} | {stored} | {stored / len(seen):.0f} | "
              f"{ms[len(ms) // 2]:.2f} |")
    bad = summary["termination"] in ("collision", "error") or summary["collisions"] > 0
    if len(tenths) >= 10:
        # The first lap has nothing mapped ahead of the robot; from the second on the local area holds both sides.
        print(f"active bytes, third to last tenth: {tenths[2]} -> {tenths[9]} ({tenths[9] / tenths[2]:.2f}x)")
    if len(tenths) >= 10 and tenths[9] > 1.5 * tenths[1]:
        print(f"active memory grew: {tenths[1]} -> {tenths[9]} bytes (second to last tenth)")
        bad = True
    if len(stored_tenths) >= 10:
        (s5, a5), (s10, a10) = stored_tenths[4], stored_tenths[9]
        (s3, a3) = stored_tenths[2]
        print(f"stored bytes, third to last tenth: {s3} -> {s10} ({s10 / s3:.2f}x; explored area {a10 / a3:.2f}x); "
              f"fifth to last: {s5} -> {s10} ({s10 / s5:.2f}x; explored area {a10 / a5:.2f}x)")
        # Where the second half's growth went: the submaps' store and the odometry-frame seen mask (drift moves
        # the patrol over new cells of the odometry frame, so the mask grows though the true area does not).
        r5, r10 = last_rows[4], last_rows[9]
        counts = "".join(f", {k} {r5[k]} -> {r10[k]}" for k in ("submaps", "vertices") if k in r5)
        print(f"second half: topology {r5['topology_bytes']} -> {r10['topology_bytes']} bytes, seen mask "
              f"{r5['seen_bytes']} -> {r10['seen_bytes']} bytes{counts}")
        if s10 / s5 > 1.1 * (a10 / a5):
            print("stored memory grew faster than the explored area over the second half")
            bad = True
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
