#!/usr/bin/env python3
"""Tabulates results/conformance/runs.jsonl (one JSON object per run) as Markdown: per planner, the goals reached
out of the runs in each world, collisions, and the mean frames and path length of the successful runs."""
import collections
import json
import sys


def main(path):
    runs = [json.loads(line) for line in open(path) if line.strip()]
    worlds = sorted({r["world"] for r in runs}, key=lambda w: (not w.startswith("scene:"), w))
    planners = sorted({r["planner"] for r in runs}, key=lambda p: (p != "hitmap", p))
    by = collections.defaultdict(list)
    for r in runs:
        by[(r["planner"], r["world"])].append(r)
    short = {w: w.replace("scene:", "").replace("sdf/turtlebot3_dqn_stages/worlds/turtlebot3_dqn_", "").replace(".world", "")
             for w in worlds}
    print("| planner | " + " | ".join(short[w] for w in worlds) + " | goals | collisions |")
    print("|---" * (len(worlds) + 3) + "|")
    for p in planners:
        cells, goals, total, collisions = [], 0, 0, 0
        for w in worlds:
            rs = by.get((p, w), [])
            g = sum(r["termination"] == "goal" for r in rs)
            c = sum(r["termination"] == "collision" for r in rs)
            goals, total, collisions = goals + g, total + len(rs), collisions + c
            cells.append(f"{g}/{len(rs)}" if rs else "-")
        print(f"| {p} | " + " | ".join(cells) + f" | {goals}/{total} | {collisions} |")
    print()
    print("Mean frames / path length (m) of the runs that reached the goal:")
    print()
    print("| planner | " + " | ".join(short[w] for w in worlds) + " |")
    print("|---" * (len(worlds) + 1) + "|")
    for p in planners:
        cells = []
        for w in worlds:
            ok = [r for r in by.get((p, w), []) if r["termination"] == "goal"]
            cells.append(f"{sum(r['frames'] for r in ok) / len(ok):.0f} / {sum(r['path_length_m'] for r in ok) / len(ok):.1f}"
                         if ok else "-")
        print(f"| {p} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/conformance/runs.jsonl")
