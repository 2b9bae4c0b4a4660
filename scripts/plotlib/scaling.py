"""`scaling`: frame time early vs late in a run and peak map memory against a size parameter."""
import math

from . import common
from .common import plt

DEFAULT_X = "param_world_size_m"
LOG_SPAN = 10.0  # log-log axes when the parameter spans more than this factor


def tenth_medians(frame_ms):
    """(median of the first tenth, median of the last tenth) of a run's per-frame times, in frame
    order; a tenth is ceil(n / 10) frames, at least one."""
    n = len(frame_ms)
    if n == 0:
        return None, None
    k = max(1, math.ceil(n / 10))
    return common.median(frame_ms[:k]), common.median(frame_ms[-k:])


def scaling_stats(conn, x=DEFAULT_X, experiment=None, planner=None):
    """One entry per experiment (YAML name) whose runs set `x`: planners[label] = list, sorted by x,
    of {x, n_runs, first_tenth_ms, last_tenth_ms, map_bytes_peak}, the last three common.summary()
    dicts over the runs (seeds) at that x. Experiments with fewer than two x values are left out;
    the second return value lists notes about them."""
    common.require(conn, "experiments", (x,))
    common.require(conn, "progress", ("runid", "time", "frame_ms"))
    has_peak = "map_bytes_peak" in common.columns(conn, "runs")
    runs = [r for r in common.load_runs(conn, experiment, planner) if r[x] is not None]
    if not runs:
        raise common.Skip(f"no run has {x} set")
    groups = {}
    for r in runs:
        groups.setdefault(r["experiment"], []).append(r)
    out, notes = [], []
    for name in sorted(groups):
        rs = groups[name]
        xs = sorted({r[x] for r in rs})
        if len(xs) < 2:
            notes.append(f"experiment '{name}' has a single {x} value ({common.fmt_value(xs[0])})")
            continue
        per = {}
        for r in rs:
            ms = [row[0] for row in conn.execute(
                "SELECT frame_ms FROM progress WHERE runid = ? ORDER BY time", (r["id"],)) if row[0] is not None]
            first, last = tenth_medians(ms)
            per.setdefault(r["planner"], {}).setdefault(r[x], []).append(
                (first, last, r.get("map_bytes_peak") if has_peak else None))
        planners = {}
        for label in sorted(per):
            pts = []
            for xv in sorted(per[label]):
                vals = per[label][xv]
                pts.append({"x": xv, "n_runs": len(vals),
                            "first_tenth_ms": common.summary(v[0] for v in vals),
                            "last_tenth_ms": common.summary(v[1] for v in vals),
                            "map_bytes_peak": common.summary(v[2] for v in vals)})
            planners[label] = pts
        out.append({"experiment": name, "x": x, "xs": xs, "planners": planners})
    return out, notes


def _errorbar(ax, pts, key, scale, **kw):
    p = [q for q in pts if q[key]]
    if not p:
        return
    xs = [q["x"] for q in p]
    m = [q[key]["mean"] * scale for q in p]
    lo = [(q[key]["mean"] - q[key]["min"]) * scale for q in p]
    hi = [(q[key]["max"] - q[key]["mean"]) * scale for q in p]
    ax.errorbar(xs, m, yerr=[lo, hi], capsize=3, marker="o", ms=4, **kw)


def plot(conn, out_dir, opts):
    x = opts.get("x") or DEFAULT_X
    exps, notes = scaling_stats(conn, x, opts.get("experiment"), opts.get("planner"))
    skipped = [{"kind": "scaling", "why": n} for n in notes]
    for n in notes:
        print(f"note: scaling: {n}")
    if not exps:
        raise common.Skip(f"no experiment sweeps {x} over two or more values")
    has_peak = "map_bytes_peak" in common.columns(conn, "runs")
    if not has_peak:
        why = "runs has no column 'map_bytes_peak': memory panel omitted"
        print(f"note: scaling: {why}")
        skipped.append({"kind": "scaling", "why": why})
    colours = common.planner_colours([lab for e in exps for lab in e["planners"]])
    paths, used = [], set()
    for e in exps:
        ncol = 2 if has_peak else 1
        fig, axes = plt.subplots(1, ncol, figsize=(6 * ncol, 4.4), squeeze=False)
        axt = axes[0][0]
        for label, pts in e["planners"].items():
            c = colours[label]
            _errorbar(axt, pts, "first_tenth_ms", 1.0, color=c, ls="-", label=f"{label}, first tenth")
            _errorbar(axt, pts, "last_tenth_ms", 1.0, color=c, ls="--", label=f"{label}, last tenth")
            if has_peak:
                _errorbar(axes[0][1], pts, "map_bytes_peak", 1e-6, color=c, label=label)
        axt.set_ylabel("median frame time (ms)")
        if has_peak:
            axes[0][1].set_ylabel("peak map memory (MB)")
        loglog = e["xs"][0] > 0 and e["xs"][-1] / e["xs"][0] > LOG_SPAN
        for ax in axes[0]:
            ax.set_xlabel(common.param_label(x))
            if loglog:
                ax.set_xscale("log")
                ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
        fig.suptitle(f"{e['experiment'] or 'all runs'}: scaling with {common.param_label(x)} "
                     "(mean, min-max over seeds)", fontsize=10)
        fig.tight_layout()
        stem = "scaling_" + common.slug(e["experiment"] or "all")
        paths.append(common.save(fig, common.unique_path(out_dir, stem, used)))
    return paths, skipped
