#!/usr/bin/env python3
"""Plots of `hitmap bench` results from the SQLite database `ompl_benchmark_statistics` writes.

  /usr/bin/python3 scripts/plots.py --db runs.db --out DIR [--kind memory|ablation|planners|scaling|all]...

Prints one line per PNG written and, as the last line, {"plots": [...], "skipped": [{"kind", "why"}]}.
A plot whose data or columns are missing is skipped (with a note), never fatal. Exit 2 when the
database is missing, unreadable or not a benchmark database.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plotlib  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", required=True, help="SQLite database from ompl_benchmark_statistics")
    ap.add_argument("--out", required=True, help="directory for the PNG files (created if missing)")
    ap.add_argument("--kind", action="append", choices=list(plotlib.KINDS) + ["all"],
                    help="plot kind, repeatable (default: all)")
    ap.add_argument("--seed", type=int, help="memory: the run to show (default: the lowest seed)")
    ap.add_argument("--x", help="ablation x / scaling parameter column "
                                "(default param_hitmap_w_d / param_world_size_m)")
    ap.add_argument("--y", help="ablation y parameter column (default param_hitmap_w_l)")
    ap.add_argument("--experiment", help="only runs of this experiment (experiments.experiment)")
    ap.add_argument("--planner", help="only this planner label (e.g. hitmap, gem_costmap)")
    a = ap.parse_args(argv)

    kinds = a.kind or ["all"]
    kinds = list(plotlib.KINDS) if "all" in kinds else list(dict.fromkeys(kinds))
    try:
        conn = plotlib.open_db(a.db)
    except plotlib.BadInput as e:
        print(f"plots.py: {e}", file=sys.stderr)
        return 2
    try:
        os.makedirs(a.out, exist_ok=True)
    except OSError as e:
        print(f"plots.py: {a.out}: cannot create output directory ({e.strerror})", file=sys.stderr)
        return 2
    opts = {"seed": a.seed, "x": a.x, "y": a.y, "experiment": a.experiment, "planner": a.planner}
    paths, skipped = plotlib.run(conn, a.out, kinds, opts)
    print(json.dumps({"plots": paths, "skipped": skipped}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
