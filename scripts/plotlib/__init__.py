"""Plots of `hitmap bench` results read from the benchmark SQLite database; one module per kind.

The plot modules (and matplotlib) are imported on first use, so refusing a bad database is quick.
"""
import importlib

from .db import BadInput, Skip, open_db  # noqa: F401

# Order of `--kind all`.
KINDS = ("memory", "ablation", "planners", "scaling")


def plot_function(kind):
    return importlib.import_module(f".{kind}", __name__).plot


def run(conn, out_dir, kinds, opts):
    """Draw `kinds` into out_dir; returns (paths, skipped) where skipped = [{"kind", "why"}]."""
    paths, skipped = [], []
    for kind in kinds:
        try:
            p, s = plot_function(kind)(conn, out_dir, opts)
        except Skip as e:
            p, s = [], [{"kind": kind, "why": str(e)}]
            print(f"note: {kind}: skipped: {e}")
        for path in p:
            print(f"wrote {path}")
        paths += p
        skipped += s
    return paths, skipped
