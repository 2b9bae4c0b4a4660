"""`memory`: per-frame map memory and frame time against simulated time (the paper's Fig. 7 and 10)."""
from . import common
from .common import plt

REQUIRED = ("runid", "time", "map_bytes", "frame_ms")
LOG_RATIO = 20.0  # log-scale memory axis when max / min exceeds this


def is_hitmap(label):
    return label.startswith("hitmap")


def memory_series(conn, seed=None, experiment=None, planner=None):
    """One entry per (experiment, world, parameter set), each with one chosen run per planner.

    The chosen run has `seed` when given (planners without it are left out), otherwise the group's
    lowest seed, or a planner's own lowest seed when it lacks that one. Returns (groups, notes).
    """
    common.require(conn, "progress", REQUIRED)
    pcols = set(common.columns(conn, "progress"))
    notes = []
    if "correction" not in pcols:
        notes.append("progress has no column 'correction': no loop-correction markers")
    has_active = "active_bytes" in pcols

    groups = {}
    for r in common.load_runs(conn, experiment, planner):
        groups.setdefault((r["experiment"], r["world"], r["parameter_set"]), []).append(r)

    out = []
    for key in sorted(groups):
        runs = groups[key]
        seeds = [r["seed"] for r in runs if r["seed"] is not None]
        want = seed if seed is not None else (min(seeds) if seeds else None)
        lines = {}
        for label in sorted({r["planner"] for r in runs}):
            mine = [r for r in runs if r["planner"] == label]
            pick = [r for r in mine if r["seed"] == want]
            if not pick and seed is None:
                own = [r["seed"] for r in mine if r["seed"] is not None]
                pick = [r for r in mine if r["seed"] == min(own)] if own else mine
            if not pick:
                notes.append(f"{key[1]} [{key[2]}]: {label} has no run with seed {seed}")
                continue
            run = pick[0]  # lowest run id among equals
            sel = "time, map_bytes, frame_ms"
            sel += ", active_bytes" if has_active else ", NULL"
            sel += ", correction" if "correction" in pcols else ", 0"
            rows = conn.execute(f"SELECT {sel} FROM progress WHERE runid = ? ORDER BY time",
                                (run["id"],)).fetchall()
            if not rows:
                notes.append(f"{key[1]} [{key[2]}]: {label} run {run['id']} has no progress rows")
                continue
            active = [row[3] for row in rows] if has_active and is_hitmap(label) else None
            if active is not None and any(a is None for a in active):
                active = None
            lines[label] = {
                "run_id": run["id"], "seed": run["seed"],
                "time": [row[0] for row in rows],
                "map_bytes": [row[1] for row in rows],
                "frame_ms": [row[2] for row in rows],
                "active_bytes": active,
                "corrections": [row[0] for row in rows if row[4]],
            }
        if lines:
            out.append({"experiment": key[0], "world": key[1], "parameter_set": key[2], "lines": lines})
    return out, notes


def memory_log_scale(lines):
    vals = []
    for ln in lines.values():
        vals += [v for v in ln["map_bytes"] if v is not None and v > 0]
        if ln["active_bytes"]:
            vals += [v for v in ln["active_bytes"] if v is not None and v > 0]
    return bool(vals) and max(vals) / min(vals) > LOG_RATIO


def _mb(values):
    return [float("nan") if v is None else v / 1e6 for v in values]


def plot(conn, out_dir, opts):
    groups, notes = memory_series(conn, opts.get("seed"), opts.get("experiment"), opts.get("planner"))
    skipped = [{"kind": "memory", "why": n} for n in notes]
    for n in notes:
        print(f"note: memory: {n}")
    if not groups:
        raise common.Skip("no runs with progress rows")
    colours = common.planner_colours([lab for g in groups for lab in g["lines"]])
    paths, used = [], set()
    for g in groups:
        fig, (axm, axt) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
        for label, ln in g["lines"].items():
            c = colours[label]
            axm.plot(ln["time"], _mb(ln["map_bytes"]), color=c, lw=1.4,
                     label=f"{label} map (seed {ln['seed']})")
            if ln["active_bytes"]:
                axm.plot(ln["time"], _mb(ln["active_bytes"]), color=c, lw=1.2, ls="--",
                         label=f"{label} active submap")
            axt.plot(ln["time"], [float("nan") if v is None else v for v in ln["frame_ms"]], color=c, lw=1.0,
                     label=label)
            for i, t in enumerate(ln["corrections"]):
                for ax in (axm, axt):
                    ax.axvline(t, color=c, lw=0.8, ls=":", alpha=0.7,
                               label=f"{label} loop correction" if (i == 0 and ax is axm) else None)
        if memory_log_scale(g["lines"]):
            axm.set_yscale("log")
        axm.set_ylabel("map memory (MB)")
        axt.set_ylabel("frame time (ms)")
        axt.set_xlabel("simulated time (s)")
        axm.legend(fontsize=8, loc="best")
        axt.legend(fontsize=8, loc="best")
        axm.grid(alpha=0.3, which="both")
        axt.grid(alpha=0.3)
        title = g["world"] + ("" if g["parameter_set"] == "default" else f"  [{g['parameter_set']}]")
        if g["experiment"]:
            title = f"{g['experiment']}: {title}"
        axm.set_title(title, fontsize=10)
        stem = "memory_" + common.slug("_".join(x for x in (g["experiment"], g["world"], g["parameter_set"]) if x))
        paths.append(common.save(fig, common.unique_path(out_dir, stem, used)))
    return paths, skipped
