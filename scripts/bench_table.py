#!/usr/bin/env python3
"""A Markdown table of a `hitmap bench` database: one row per (experiment, world, parameter set, planner).

  /usr/bin/python3 scripts/bench_table.py runs.db [--experiment NAME]

Columns: runs, goals, frames and path / optimal (means over the runs that reached the goal), heading reversals,
peak map and active bytes, median per-frame ms, loops accepted / rejected and false loops (ground truth) accepted
/ all (means over all runs), and, from the progress rows, the median per-frame ms at loop corrections. Exit 2 for a database it cannot read.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plotlib  # noqa: E402
from plotlib.common import load_runs, path_ratio, summary, median  # noqa: E402


def fmt(v, digits=1):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def correction_ms(conn, run_id):
    """(median frame ms at correction frames, median over all frames) of one run, or (None, None)."""
    cols = plotlib.db.columns(conn, "progress") if "progress" in plotlib.db.tables(conn) else []
    if "frame_ms" not in cols:
        return None, None
    rows = conn.execute("SELECT frame_ms, %s FROM progress WHERE runid = ?" %
                        ("correction" if "correction" in cols else "0"), (run_id,)).fetchall()
    all_ms = [r[0] for r in rows if r[0] is not None]
    at = [r[0] for r in rows if r[0] is not None and r[1]]
    return (median(at) if at else None), (median(all_ms) if all_ms else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("db")
    ap.add_argument("--experiment")
    a = ap.parse_args(argv)
    try:
        conn = plotlib.open_db(a.db)
    except plotlib.BadInput as e:
        print(f"bench_table.py: {e}", file=sys.stderr)
        return 2
    runs = load_runs(conn, experiment=a.experiment)
    groups = {}
    for r in runs:
        groups.setdefault((r["experiment"], r["world"], r["parameter_set"], r["planner"]), []).append(r)
    print("| experiment | world | parameters | planner | runs | goals | frames | path / optimal | reversals "
          "| map bytes peak | active bytes peak | frame ms p50 | ms at corrections | loops acc / rej | false loops acc / all |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (exp, world, params, planner), rs in sorted(groups.items()):
        ok = [r for r in rs if r["solved"]]
        mean = lambda key, pool: (summary([r.get(key) for r in pool]) or {}).get("mean")  # noqa: E731
        ratio = summary([path_ratio(r) for r in ok])
        at = [correction_ms(conn, r["id"]) for r in rs]
        at_ms = [x[0] for x in at if x[0] is not None]
        loops = f"{fmt(mean('loops_accepted', rs))} / {fmt(mean('loops_rejected', rs))}"
        false_loops = f"{fmt(mean('loops_false_accepted', rs))} / {fmt(mean('loops_false', rs))}"
        print(f"| {exp} | {world} | {params} | {planner} | {len(rs)} | {len(ok)} | {fmt(mean('frames', ok), 0)} "
              f"| {fmt(ratio['mean'] if ratio else None, 2)} | {fmt(mean('reversals', ok))} "
              f"| {fmt(mean('map_bytes_peak', rs), 0)} | {fmt(mean('active_bytes_peak', rs), 0)} "
              f"| {fmt(mean('frame_ms_p50', rs), 2)} | {fmt(median(at_ms) if at_ms else None, 2)} | {loops} | {false_loops} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
