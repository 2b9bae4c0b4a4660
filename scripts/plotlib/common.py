"""Loading runs from the benchmark database and helpers shared by the plot modules.

The aggregation functions of the plot modules return plain numbers so tests can check them; only
their plot() functions draw.
"""
import math
import os
import re

import matplotlib

matplotlib.use("Agg")  # no display; must precede pyplot
import matplotlib.pyplot as plt  # noqa: E402

from .db import BadInput, Skip, columns, open_db, require, tables  # noqa: E402,F401

DPI = 150
PLANNER_PREFIX = "exploration_"


def planner_label(name):
    return name[len(PLANNER_PREFIX):] if name and name.startswith(PLANNER_PREFIX) else (name or "?")


def _int_or_none(v):
    try:
        return int(v)
    except (TypeError, ValueError):
        return None


def load_runs(conn, experiment=None, planner=None):
    """One dict per run: every runs column, plus planner (label), world, parameter_set, experiment,
    seed, and every experiments column named param_*.

    Tolerates the older schema: world falls back to experiments.name, parameter_set to "default",
    experiment to "" and runs.seed to experiments.seed (one run per experiment in `hitmap navigate` logs).
    """
    rcols = columns(conn, "runs")
    ecols = columns(conn, "experiments")
    params = [c for c in ecols if c.startswith("param_")]
    sel = [f"r.{c} AS r_{c}" for c in rcols]
    sel += [f"e.{c} AS e_{c}" for c in ecols]
    sel.append("p.name AS p_name")
    rows = conn.execute(
        f"SELECT {', '.join(sel)} FROM runs r JOIN experiments e ON r.experimentid = e.id "
        "JOIN plannerConfigs p ON r.plannerid = p.id ORDER BY r.id").fetchall()
    out = []
    for row in rows:
        d = {c: row[f"r_{c}"] for c in rcols}
        e = {c: row[f"e_{c}"] for c in ecols}
        d["planner"] = planner_label(row["p_name"])
        d["world"] = e.get("world") or e.get("name") or "?"
        d["parameter_set"] = e.get("parameter_set") or "default"
        d["experiment"] = e.get("experiment") or ""
        seed = d.get("seed")
        d["seed"] = _int_or_none(seed if seed is not None else e.get("seed"))
        for p in params:
            d[p] = e[p]
        d["solved"] = bool(d.get("solved"))
        if experiment is not None and d["experiment"] != experiment:
            continue
        if planner is not None and d["planner"] != planner:
            continue
        out.append(d)
    return out


def path_ratio(run):
    p, o = run.get("path_length_m"), run.get("optimal_length_m")
    if p is None or o is None or o <= 0:
        return None
    return p / o


def summary(values):
    """mean / min / max / std / n of the non-None values; None when there are none."""
    v = [float(x) for x in values if x is not None]
    if not v:
        return None
    m = sum(v) / len(v)
    std = math.sqrt(sum((x - m) ** 2 for x in v) / len(v))
    return {"mean": m, "min": min(v), "max": max(v), "std": std, "n": len(v)}


def median(values):
    v = sorted(values)
    n = len(v)
    if n == 0:
        return None
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def slug(text):
    s = re.sub(r"[^A-Za-z0-9._-]+", "_", str(text)).strip("_")
    return s or "x"


def unique_path(out_dir, stem, used):
    """out_dir/stem.png, with a counter when two groups slug to the same name."""
    name, k = stem, 2
    while name in used:
        name = f"{stem}_{k}"
        k += 1
    used.add(name)
    return os.path.join(out_dir, name + ".png")


def planner_colours(labels):
    cmap = plt.get_cmap("tab10")
    return {lab: cmap(i % 10) for i, lab in enumerate(sorted(set(labels)))}


def save(fig, path):
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return path


def param_label(col):
    """param_hitmap_w_d -> hitmap_w_d (the '.' of the key became '_' in the column name)."""
    return col[len("param_"):] if col.startswith("param_") else col


def fmt_value(v):
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def available_panels(conn, kind, panels):
    """The (key, label) of the panels whose run columns exist, and a skip entry (printed as a note) per other.

    panels: (key, label, needed run columns) triples.
    """
    rcols = set(columns(conn, "runs"))
    kept, skipped = [], []
    for key, lab, need in panels:
        missing = [c for c in need if c not in rcols]
        if missing:
            why = f"runs has no column '{missing[0]}': panel '{lab.splitlines()[0]}' omitted"
            print(f"note: {kind}: {why}")
            skipped.append({"kind": kind, "why": why})
        else:
            kept.append((key, lab))
    return kept, skipped
