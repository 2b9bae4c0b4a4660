"""`ablation`: heat maps over two swept parameters of frames, path ratio and reversals (successful runs)."""
import numpy as np
from matplotlib.patches import Rectangle

from . import common
from .common import plt

DEFAULT_X = "param_hitmap_w_d"
DEFAULT_Y = "param_hitmap_w_l"

# (cell key, colour-bar label); means over the successful runs of a cell.
METRICS = [
    ("frames_mean", "frames to goal (count)"),
    ("path_ratio_mean", "path / optimal length (ratio)"),
    ("reversals_mean", "heading reversals (count)"),
]


def _mean(v):
    v = [float(a) for a in v if a is not None]
    return sum(v) / len(v) if v else None


def ablation_cells(conn, x=DEFAULT_X, y=DEFAULT_Y, experiment=None, planner=None):
    """One entry per (world, planner): sorted xs / ys and cells[(x, y)] = {n_runs, n_success,
    success_rate, frames_mean, path_ratio_mean, reversals_mean}. The means are over the successful
    runs of the cell (None when there are none). Runs whose x or y is NULL are left out."""
    common.require(conn, "experiments", (x, y))
    common.require(conn, "runs", ("solved", "frames"))
    runs = [r for r in common.load_runs(conn, experiment, planner) if r[x] is not None and r[y] is not None]
    if not runs:
        raise common.Skip(f"no run has both {x} and {y} set")
    by = {}
    for r in runs:
        by.setdefault((r["world"], r["planner"]), []).append(r)
    out = []
    for (world, label) in sorted(by):
        rs = by[(world, label)]
        cells = {}
        for r in rs:
            cells.setdefault((r[x], r[y]), []).append(r)
        stats = {}
        for k, members in cells.items():
            ok = [r for r in members if r["solved"]]
            stats[k] = {
                "n_runs": len(members),
                "n_success": len(ok),
                "success_rate": len(ok) / len(members),
                "frames_mean": _mean(r["frames"] for r in ok),
                "path_ratio_mean": _mean(common.path_ratio(r) for r in ok),
                "reversals_mean": _mean(r.get("reversals") for r in ok),
            }
        out.append({"world": world, "planner": label, "x": x, "y": y,
                    "xs": sorted({k[0] for k in cells}), "ys": sorted({k[1] for k in cells}), "cells": stats})
    return out


def plot(conn, out_dir, opts):
    x, y = opts.get("x") or DEFAULT_X, opts.get("y") or DEFAULT_Y
    figs = ablation_cells(conn, x, y, opts.get("experiment"), opts.get("planner"))
    need = {"path_ratio_mean": ("path_length_m", "optimal_length_m"), "reversals_mean": ("reversals",)}
    metrics, skipped = common.available_panels(conn, "ablation",
                                               [(key, lab, need.get(key, ())) for key, lab in METRICS])
    paths, used = [], set()
    many = len({f["planner"] for f in figs}) > 1
    for f in figs:
        xs, ys, cells = f["xs"], f["ys"], f["cells"]
        fig, axes = plt.subplots(1, len(metrics), figsize=(5.2 * len(metrics), 4.4), squeeze=False,
                                 layout="constrained")
        for ax, (key, lab) in zip(axes[0], metrics):
            grid = np.full((len(ys), len(xs)), np.nan)
            for (xv, yv), c in cells.items():
                if c[key] is not None:
                    grid[ys.index(yv), xs.index(xv)] = c[key]
            im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", cmap="viridis", aspect="auto")
            fig.colorbar(im, ax=ax, label=lab)
            for j, yv in enumerate(ys):
                for i, xv in enumerate(xs):
                    c = cells.get((xv, yv))
                    if c is None:
                        ax.add_patch(Rectangle((i - 0.5, j - 0.5), 1, 1, facecolor="white", edgecolor="0.8"))
                        ax.text(i, j, "no runs", ha="center", va="center", fontsize=7, color="0.4")
                        continue
                    if c[key] is None:
                        ax.add_patch(Rectangle((i - 0.5, j - 0.5), 1, 1, facecolor="0.85", edgecolor="0.5",
                                               hatch="///", lw=0.5))
                        txt = f"no success\n0/{c['n_runs']}"
                    else:
                        txt = f"{c[key]:.3g}\n{100 * c['success_rate']:.0f}% ok"
                    ax.text(i, j, txt, ha="center", va="center", fontsize=8,
                            color="black" if c[key] is None else "white",
                            bbox=None if c[key] is None else dict(boxstyle="round,pad=0.1", fc="black",
                                                                  alpha=0.35, lw=0))
            ax.set_xticks(range(len(xs)), [common.fmt_value(v) for v in xs])
            ax.set_yticks(range(len(ys)), [common.fmt_value(v) for v in ys])
            ax.set_xlabel(common.param_label(x))
            ax.set_ylabel(common.param_label(y))
            ax.set_title(lab.split(" (")[0] + " (mean, successful runs)", fontsize=9)
        if any(c["n_success"] == 0 for c in cells.values()):
            fig.legend(handles=[Rectangle((0, 0), 1, 1, facecolor="0.85", edgecolor="0.5", hatch="///",
                                          label="no successful run")], loc="lower right", fontsize=8)
        fig.suptitle(f"{f['world']}: {f['planner']} (cell text: mean, success rate over seeds)", fontsize=10)
        stem = "ablation_" + common.slug(f["world"] + (f"_{f['planner']}" if many else ""))
        paths.append(common.save(fig, common.unique_path(out_dir, stem, used)))
    return paths, skipped
