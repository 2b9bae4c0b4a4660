"""`planners`: per world, one bar per planner: success rate, frames, path ratio, median frame time."""
import numpy as np

from . import common
from .common import plt

# (stat key, axis label, runs columns needed, successful runs only)
PANELS = [
    ("success_rate", "success rate\n(fraction of seeds)", ("solved",), False),
    ("frames", "frames to goal\n(count, successful runs)", ("frames",), True),
    ("path_ratio", "path / optimal length\n(ratio, successful runs)", ("path_length_m", "optimal_length_m"), True),
    ("frame_ms_p50", "median frame time\n(ms, all runs)", ("frame_ms_p50",), False),
]


def short_set(pset):
    """hitmap.w_d=0.5,hitmap.w_l=0.2 -> w_d=0.5,w_l=0.2 (the bar label; the key's module is implied)."""
    return ",".join(p.split(".", 1)[1] if "." in p.split("=", 1)[0] else p for p in pset.split(","))


def planner_stats(conn, experiment=None, planner=None):
    """One entry per world: bars = one per (planner, parameter set), each with n_runs, success_rate
    and common.summary() dicts (mean/min/max/std/n, or None) for frames and path_ratio over the
    successful runs and frame_ms_p50 over all runs."""
    common.require(conn, "runs", ("solved",))
    rcols = set(common.columns(conn, "runs"))
    runs = common.load_runs(conn, experiment, planner)
    if not runs:
        raise common.Skip("no runs")
    worlds = {}
    for r in runs:
        worlds.setdefault(r["world"], {}).setdefault((r["planner"], r["parameter_set"]), []).append(r)
    out = []
    for world in sorted(worlds):
        groups = worlds[world]
        several_sets = len({k[1] for k in groups}) > 1
        bars = []
        for (label, pset) in sorted(groups):
            rs = groups[(label, pset)]
            ok = [r for r in rs if r["solved"]]
            bars.append({
                "planner": label, "parameter_set": pset,
                "label": label + (f" [{short_set(pset)}]" if several_sets and pset != "default" else ""),
                "n_runs": len(rs),
                "success_rate": len(ok) / len(rs),
                "frames": common.summary(r["frames"] for r in ok) if "frames" in rcols else None,
                "path_ratio": common.summary(common.path_ratio(r) for r in ok),
                "frame_ms_p50": common.summary(r["frame_ms_p50"] for r in rs) if "frame_ms_p50" in rcols else None,
            })
        out.append({"world": world, "bars": bars})
    return out


def plot(conn, out_dir, opts):
    worlds = planner_stats(conn, opts.get("experiment"), opts.get("planner"))
    panels, skipped = common.available_panels(conn, "planners", [(key, lab, need) for key, lab, need, _ in PANELS])
    colours = common.planner_colours([b["planner"] for w in worlds for b in w["bars"]])
    paths, used = [], set()
    for w in worlds:
        bars = w["bars"]
        n = len(bars)
        ncol = 2 if len(panels) > 1 else 1
        nrow = (len(panels) + ncol - 1) // ncol
        fig, axes = plt.subplots(nrow, ncol, figsize=(max(4.0, 0.5 * n + 1.8) * ncol, 3.6 * nrow + 0.8),
                                 squeeze=False)
        for ax in axes.flat[len(panels):]:
            ax.set_visible(False)
        xs = np.arange(n)
        for ax, (key, lab) in zip(axes.flat, panels):
            cols = [colours[b["planner"]] for b in bars]
            if key == "success_rate":
                vals = [b["success_rate"] for b in bars]
                ax.bar(xs, vals, color=cols)
                ax.set_ylim(0, 1.05)
                for i, b in enumerate(bars):
                    ax.text(i, vals[i] + 0.01, f"{round(vals[i] * b['n_runs'])}/{b['n_runs']}",
                            ha="center", va="bottom", fontsize=7)
            else:
                means = [b[key]["mean"] if b[key] else 0.0 for b in bars]
                lo = [b[key]["mean"] - b[key]["min"] if b[key] else 0.0 for b in bars]
                hi = [b[key]["max"] - b[key]["mean"] if b[key] else 0.0 for b in bars]
                ax.bar(xs, means, color=cols, yerr=[lo, hi], capsize=4, ecolor="0.2")
                for i, b in enumerate(bars):
                    if not b[key]:
                        ax.text(i, 0, "n/a", ha="center", va="bottom", fontsize=7)
            ax.set_xticks(xs, [b["label"] for b in bars], rotation=30 if n > 2 else 0,
                          ha="right" if n > 2 else "center", fontsize=8)
            ax.set_ylabel(lab, fontsize=9)
            ax.grid(axis="y", alpha=0.3)
        handles = [plt.Rectangle((0, 0), 1, 1, color=colours[p]) for p in sorted({b["planner"] for b in bars})]
        fig.legend(handles, sorted({b["planner"] for b in bars}), loc="upper right", fontsize=8,
                   title="planner (whiskers: min-max over seeds)", title_fontsize=8)
        fig.suptitle(w["world"], fontsize=10, x=0.02, ha="left")
        fig.tight_layout(rect=(0, 0, 1, 1 - 0.7 / fig.get_figheight()))
        stem = "planners_" + common.slug(w["world"])
        paths.append(common.save(fig, common.unique_path(out_dir, stem, used)))
    return paths, skipped
