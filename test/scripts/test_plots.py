"""Tests of scripts/plots.py and scripts/plotlib on a synthetic benchmark database in the final schema.

Run from the repository root:  /usr/bin/python3 -m unittest discover -s test/scripts
The database is generated deterministically (random.Random(SEED)); the expected numbers are computed
here from the generator's own run list, independently of plotlib's SQL.
"""
import contextlib
import io
import json
import math
import os
import random
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "plots.py")
sys.path.insert(0, os.path.join(REPO, "scripts"))

import plotlib  # noqa: E402
from plotlib import ablation, memory, planners, scaling  # noqa: E402

SEED = 20240611
TERMINATIONS = ["goal", "collision", "timeout", "stuck", "gave_up", "error"]

EXPERIMENT_COLS = [
    ("name", "VARCHAR(512)"), ("totaltime", "REAL"), ("timelimit", "REAL"), ("memorylimit", "REAL"),
    ("runcount", "INTEGER"), ("version", "VARCHAR(128)"), ("hostname", "VARCHAR(1024)"), ("cpuinfo", "TEXT"),
    ("date", "DATETIME"), ("seed", "VARCHAR(24)"), ("setup", "TEXT"), ("frame_period_s", "REAL"),
    ("max_frames", "INTEGER"), ("profile", "TEXT"), ("world", "TEXT"), ("experiment", "TEXT"),
    ("parameter_set", "TEXT"), ("param_hitmap_w_d", "REAL"), ("param_hitmap_w_l", "REAL"),
    ("param_world_size_m", "REAL"),
]
RUN_COLS = [
    ("time", "REAL"), ("solved", "BOOLEAN"), ("termination", "ENUM"), ("seed", "INTEGER"), ("frames", "INTEGER"),
    ("collisions", "INTEGER"), ("loops_detected", "INTEGER"), ("loops_accepted", "INTEGER"),
    ("loops_rejected", "INTEGER"), ("map_bytes_peak", "INTEGER"), ("map_bytes_final", "INTEGER"),
    ("active_bytes_peak", "INTEGER"), ("reversals", "INTEGER"), ("vertices", "INTEGER"), ("submaps", "INTEGER"),
    ("sim_time_s", "REAL"), ("path_length_m", "REAL"), ("optimal_length_m", "REAL"), ("final_distance_m", "REAL"),
    ("frame_ms_p50", "REAL"), ("frame_ms_p95", "REAL"), ("frame_ms_max", "REAL"), ("real_time_factor", "REAL"),
    ("error", "TEXT"),
]
PROGRESS_COLS = [
    ("time", "REAL"), ("frame_ms", "REAL"), ("map_bytes", "INTEGER"), ("active_bytes", "INTEGER"),
    ("vertices", "INTEGER"), ("submaps", "INTEGER"), ("frontier_clusters", "INTEGER"), ("correction", "INTEGER"),
    ("loop_accepted", "INTEGER"), ("loop_rejected", "INTEGER"),
]
MAX_FRAMES = 600
CORRECTION_FRAMES = (7, 13)  # hitmap runs of paper_planners: a pose correction at these frames


def generate_runs():
    """The synthetic runs: a list of dicts (experiment-level keys plus run values and progress rows)."""
    rng = random.Random(SEED)
    runs = []

    def progress(n, label, base_bytes, growth, corrections=()):
        rows = []
        for i in range(n):
            scale = 8 if label == "gem_costmap" else 1
            rows.append({"time": 0.5 * i, "frame_ms": round(rng.uniform(0.5, 1.5) * scale, 4),
                         "map_bytes": int(base_bytes + growth * i),
                         "active_bytes": int(0.9 * (base_bytes + growth * i)),
                         "vertices": 10 * i, "submaps": 1 + i // 10, "frontier_clusters": 3,
                         "correction": 1 if i in corrections else 0, "loop_accepted": 1 if i in corrections else 0,
                         "loop_rejected": 0})
        return rows

    def run(exp, world, pset, label, seed, solved, frames, path, optimal, reversals, prog, params=None,
            peak=None):
        runs.append({"experiment": exp, "world": world, "parameter_set": pset, "planner": label, "seed": seed,
                     "params": params or {}, "solved": solved, "frames": frames, "path_length_m": path,
                     "optimal_length_m": optimal, "reversals": reversals,
                     "frame_ms_p50": sorted(p["frame_ms"] for p in prog)[len(prog) // 2],
                     "map_bytes_peak": peak if peak is not None else max(p["map_bytes"] for p in prog),
                     "progress": prog})

    # Ablation: hitmap only, w_d x w_l, seeds 1..3. Cell (0.2, 0.5) never succeeds; (0.8, 0.2) fails for seed 3.
    for wd in (0.2, 0.5, 0.8):
        for wl in (0.2, 0.5):
            for seed in (1, 2, 3):
                ok = not (wd == 0.2 and wl == 0.5) and not (wd == 0.8 and wl == 0.2 and seed == 3)
                frames = 100 + int(round(100 * wd)) + 7 * seed + (30 if wl == 0.5 else 0) if ok else MAX_FRAMES
                run("paper_ablation", "scene:bugtrap", f"hitmap.w_d={wd},hitmap.w_l={wl}", "hitmap", seed, ok,
                    frames, 30 + 10 * wd + 0.5 * seed, 28.5, seed + int(round(10 * wl)),
                    progress(20, "hitmap", 250000, 10000),
                    params={"param_hitmap_w_d": wd, "param_hitmap_w_l": wl})
    # Planners: two worlds, three planners, seeds 1..3.
    for world in ("scene:bugtrap", "scene:rooms"):
        for label in ("hitmap", "gem_costmap", "ompl_RRT"):
            for seed in (1, 2, 3):
                ok = {"hitmap": True, "gem_costmap": not (world == "scene:rooms" and seed == 2),
                      "ompl_RRT": seed == 1}[label]
                base = 2_000_000 if label == "gem_costmap" else 250_000
                growth = 2_000_000 if label == "gem_costmap" else 5_000
                prog = progress(20, label, base, growth, CORRECTION_FRAMES if label == "hitmap" else ())
                run("paper_planners", world, "default", label, seed, ok,
                    rng.randint(150, 300) if ok else MAX_FRAMES, round(rng.uniform(30, 60), 3),
                    round(rng.uniform(25, 30), 3), rng.randint(0, 9), prog)
    # Scaling: scene size 10, 40, 160 (a 16x span: log-log), two planners, seeds 1..2.
    for size in (10, 40, 160):
        for label in ("hitmap", "gem_costmap"):
            for seed in (1, 2):
                n = 10 + size // 2
                run("paper_scaling", f"scene:bugtrap?size={size}", f"scene.size={size}", label, seed, True, n,
                    2.0 * size, 1.5 * size, 1, progress(n, label, 100000, 1000),
                    params={"param_world_size_m": float(size)},
                    peak=int(size * size * (1000 if label == "gem_costmap" else 100)) + seed)
    return runs


def make_db(path, runs, omit=(), legacy=False):
    """Write `runs` as ompl_benchmark_statistics would (final schema). `omit`: "table.column" names to
    leave out. `legacy`: today's `hitmap navigate` layout instead (one experiment per run, the seed in
    experiments.seed, no experiment / parameter_set / param_* / runs.seed columns)."""
    omit = set(omit)
    if legacy:
        omit |= {"experiments.experiment", "experiments.parameter_set", "experiments.param_hitmap_w_d",
                 "experiments.param_hitmap_w_l", "experiments.param_world_size_m", "runs.seed", "runs.error",
                 "progress.frontier_clusters", "progress.correction", "progress.loop_accepted",
                 "progress.loop_rejected"}
    ecols = [c for c in EXPERIMENT_COLS if f"experiments.{c[0]}" not in omit]
    rcols = [c for c in RUN_COLS if f"runs.{c[0]}" not in omit]
    pcols = [c for c in PROGRESS_COLS if f"progress.{c[0]}" not in omit]
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, "
                 + ", ".join(f"{n} {t}" for n, t in ecols) + ")")
    conn.execute("CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, "
                 "settings TEXT)")
    conn.execute("CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value))")
    conn.execute("CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER, "
                 + ", ".join(f"{n} {t}" for n, t in rcols) + ")")
    if "progress" not in omit:
        conn.execute("CREATE TABLE progress (runid INTEGER, " + ", ".join(f"{n} {t}" for n, t in pcols)
                     + ", PRIMARY KEY (runid, time))")
    for i, t in enumerate(TERMINATIONS):
        conn.execute("INSERT INTO enums VALUES ('termination', ?, ?)", (i, t))
    exp_ids, cfg_ids = {}, {}
    for r in runs:
        ekey = (r["experiment"], r["world"], r["parameter_set"], r["seed"] if legacy else None)
        if ekey not in exp_ids:
            vals = {"name": f"{r['experiment']}_{r['world']}", "world": r["world"], "profile": "sim",
                    "frame_period_s": 0.5, "max_frames": MAX_FRAMES, "experiment": r["experiment"],
                    "parameter_set": r["parameter_set"], "seed": str(r["seed"]) if legacy else "0",
                    "runcount": 1, **r["params"]}
            names = [n for n, _ in ecols if n in vals]
            cur = conn.execute(f"INSERT INTO experiments ({', '.join(names)}) VALUES ({', '.join('?' * len(names))})",
                               [vals[n] for n in names])
            exp_ids[ekey] = cur.lastrowid
        ckey = (r["planner"], r["parameter_set"])
        if ckey not in cfg_ids:
            cur = conn.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)",
                               ("exploration_" + r["planner"], r["parameter_set"]))
            cfg_ids[ckey] = cur.lastrowid
        vals = {"time": 0.1, "solved": int(r["solved"]),
                "termination": 0 if r["solved"] else TERMINATIONS.index("timeout"), "seed": r["seed"],
                "frames": r["frames"], "collisions": 0, "loops_detected": 2, "loops_accepted": 2, "loops_rejected": 0,
                "map_bytes_peak": r["map_bytes_peak"], "map_bytes_final": r["map_bytes_peak"],
                "active_bytes_peak": r["map_bytes_peak"], "reversals": r["reversals"], "vertices": 100, "submaps": 2,
                "sim_time_s": 0.5 * r["frames"], "path_length_m": r["path_length_m"],
                "optimal_length_m": r["optimal_length_m"], "final_distance_m": 0.3,
                "frame_ms_p50": r["frame_ms_p50"], "frame_ms_p95": 2.0, "frame_ms_max": 3.0,
                "real_time_factor": 100.0, "error": None}
        names = [n for n, _ in rcols]
        cur = conn.execute(f"INSERT INTO runs (experimentid, plannerid, {', '.join(names)}) "
                           f"VALUES (?, ?, {', '.join('?' * len(names))})",
                           [exp_ids[ekey], cfg_ids[ckey]] + [vals[n] for n in names])
        r["run_id"] = cur.lastrowid
        if "progress" not in omit:
            names = [n for n, _ in pcols]
            conn.executemany(f"INSERT INTO progress (runid, {', '.join(names)}) "
                             f"VALUES (?, {', '.join('?' * len(names))})",
                             [[r["run_id"]] + [p[n] for n in names] for p in r["progress"]])
    conn.commit()
    conn.close()


def png_size(path):
    """(width, height) from the IHDR chunk; raises if the file is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


def mean(v):
    return sum(v) / len(v)


def quiet(fn, *args):
    """fn(*args) with its "wrote ..." / "note: ..." lines kept off the test output."""
    with contextlib.redirect_stdout(io.StringIO()):
        return fn(*args)


def run_cli(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, timeout=60)


class PlotsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="hitmap_test_plots_")
        cls.runs = generate_runs()
        cls.db = os.path.join(cls.tmp, "runs.db")
        make_db(cls.db, cls.runs)
        cls.conn = plotlib.open_db(cls.db)

    @classmethod
    def tearDownClass(cls):
        cls.conn.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def out_dir(self, name):
        d = os.path.join(self.tmp, name)
        os.makedirs(d, exist_ok=True)
        return d

    def assert_pngs(self, paths, min_w=500, min_h=350):
        self.assertTrue(paths)
        for p in paths:
            self.assertTrue(os.path.isfile(p), p)
            w, h = png_size(p)
            self.assertGreaterEqual(w, min_w, p)
            self.assertGreaterEqual(h, min_h, p)
            self.assertLess(w, 6000, p)
            self.assertGreater(os.path.getsize(p), 15000, p)

    # --- aggregation ---------------------------------------------------------------------------

    def test_ablation_cells_match_independent_means(self):
        figs = ablation.ablation_cells(self.conn)
        self.assertEqual([(f["world"], f["planner"]) for f in figs], [("scene:bugtrap", "hitmap")])
        f = figs[0]
        self.assertEqual(f["xs"], [0.2, 0.5, 0.8])
        self.assertEqual(f["ys"], [0.2, 0.5])
        for wd in f["xs"]:
            for wl in f["ys"]:
                mine = [r for r in self.runs if r["params"].get("param_hitmap_w_d") == wd
                        and r["params"].get("param_hitmap_w_l") == wl]
                ok = [r for r in mine if r["solved"]]
                c = f["cells"][(wd, wl)]
                with self.subTest(seed=SEED, w_d=wd, w_l=wl):
                    self.assertEqual(c["n_runs"], 3)
                    self.assertEqual(c["n_success"], len(ok))
                    self.assertAlmostEqual(c["success_rate"], len(ok) / 3)
                    if not ok:
                        self.assertIsNone(c["frames_mean"])
                        self.assertIsNone(c["path_ratio_mean"])
                        self.assertIsNone(c["reversals_mean"])
                        continue
                    self.assertAlmostEqual(c["frames_mean"], mean([r["frames"] for r in ok]))
                    self.assertAlmostEqual(c["path_ratio_mean"],
                                           mean([r["path_length_m"] / r["optimal_length_m"] for r in ok]))
                    self.assertAlmostEqual(c["reversals_mean"], mean([r["reversals"] for r in ok]))
        # Hand-checked: (0.8, 0.2) succeeds for seeds 1, 2 only: frames 100 + 80 + 7 s -> 187, 194.
        self.assertAlmostEqual(f["cells"][(0.8, 0.2)]["frames_mean"], 190.5)
        self.assertEqual(f["cells"][(0.2, 0.5)]["n_success"], 0)

    def test_planner_stats(self):
        worlds = {w["world"]: w for w in planners.planner_stats(self.conn, experiment="paper_planners")}
        self.assertEqual(sorted(worlds), ["scene:bugtrap", "scene:rooms"])
        for world, w in worlds.items():
            self.assertEqual([b["planner"] for b in w["bars"]], ["gem_costmap", "hitmap", "ompl_RRT"])
            for b in w["bars"]:
                mine = [r for r in self.runs if r["experiment"] == "paper_planners" and r["world"] == world
                        and r["planner"] == b["planner"]]
                ok = [r for r in mine if r["solved"]]
                with self.subTest(seed=SEED, world=world, planner=b["planner"]):
                    self.assertEqual(b["n_runs"], 3)
                    self.assertAlmostEqual(b["success_rate"], len(ok) / 3)
                    fr = [r["frames"] for r in ok]
                    self.assertAlmostEqual(b["frames"]["mean"], mean(fr))
                    self.assertEqual((b["frames"]["min"], b["frames"]["max"]), (min(fr), max(fr)))
                    pr = [r["path_length_m"] / r["optimal_length_m"] for r in ok]
                    self.assertAlmostEqual(b["path_ratio"]["mean"], mean(pr))
                    self.assertAlmostEqual(b["path_ratio"]["max"], max(pr))
                    ms = [r["frame_ms_p50"] for r in mine]  # all runs, not only successful ones
                    self.assertAlmostEqual(b["frame_ms_p50"]["mean"], mean(ms))
                    self.assertAlmostEqual(b["frame_ms_p50"]["min"], min(ms))
        self.assertAlmostEqual(worlds["scene:rooms"]["bars"][0]["success_rate"], 2 / 3)
        self.assertAlmostEqual(worlds["scene:bugtrap"]["bars"][2]["success_rate"], 1 / 3)

    def test_planner_stats_label_parameter_sets(self):
        # scene:bugtrap holds the default set (paper_planners) and six ablation sets of hitmap.
        w = [w for w in planners.planner_stats(self.conn) if w["world"] == "scene:bugtrap"][0]
        labels = [b["label"] for b in w["bars"]]
        self.assertIn("hitmap", labels)
        self.assertIn("hitmap [w_d=0.5,w_l=0.2]", labels)
        self.assertEqual(len(labels), 3 + 6)

    def test_tenth_medians(self):
        self.assertEqual(scaling.tenth_medians([]), (None, None))
        self.assertEqual(scaling.tenth_medians([4.0]), (4.0, 4.0))
        # 15 frames: a tenth is 2 frames.
        ms = [1.0, 3.0] + [9.0] * 11 + [20.0, 30.0]
        self.assertEqual(scaling.tenth_medians(ms), (2.0, 25.0))
        # 30 frames: 3 frames, odd median.
        ms = [5.0, 1.0, 2.0] + [0.0] * 24 + [7.0, 9.0, 8.0]
        self.assertEqual(scaling.tenth_medians(ms), (2.0, 8.0))

    def test_scaling_stats(self):
        exps, notes = scaling.scaling_stats(self.conn)
        self.assertEqual(notes, [])
        self.assertEqual([e["experiment"] for e in exps], ["paper_scaling"])
        e = exps[0]
        self.assertEqual(e["xs"], [10.0, 40.0, 160.0])
        self.assertEqual(sorted(e["planners"]), ["gem_costmap", "hitmap"])
        for label, pts in e["planners"].items():
            self.assertEqual([p["x"] for p in pts], [10.0, 40.0, 160.0])
            for p in pts:
                mine = [r for r in self.runs if r["experiment"] == "paper_scaling" and r["planner"] == label
                        and r["params"]["param_world_size_m"] == p["x"]]
                firsts, lasts = [], []
                for r in mine:
                    ms = [q["frame_ms"] for q in sorted(r["progress"], key=lambda q: q["time"])]
                    k = math.ceil(len(ms) / 10)
                    a, b = sorted(ms[:k]), sorted(ms[-k:])
                    firsts.append(a[k // 2] if k % 2 else (a[k // 2 - 1] + a[k // 2]) / 2)
                    lasts.append(b[k // 2] if k % 2 else (b[k // 2 - 1] + b[k // 2]) / 2)
                with self.subTest(seed=SEED, planner=label, size=p["x"]):
                    self.assertEqual(p["n_runs"], 2)
                    self.assertAlmostEqual(p["first_tenth_ms"]["mean"], mean(firsts))
                    self.assertAlmostEqual(p["last_tenth_ms"]["max"], max(lasts))
                    self.assertAlmostEqual(p["map_bytes_peak"]["mean"], mean([r["map_bytes_peak"] for r in mine]))
        # Hand-checked: gem_costmap at size 40 peaks at 40 * 40 * 1000 + seed bytes.
        self.assertAlmostEqual(e["planners"]["gem_costmap"][1]["map_bytes_peak"]["mean"], 1_600_001.5)

    def test_memory_series_lowest_seed_and_corrections(self):
        groups, notes = memory.memory_series(self.conn, experiment="paper_planners")
        self.assertEqual(notes, [])
        self.assertEqual([(g["world"], g["parameter_set"]) for g in groups],
                         [("scene:bugtrap", "default"), ("scene:rooms", "default")])
        for g in groups:
            self.assertEqual(sorted(g["lines"]), ["gem_costmap", "hitmap", "ompl_RRT"])
            for label, ln in g["lines"].items():
                want = [r for r in self.runs if r["experiment"] == "paper_planners" and r["world"] == g["world"]
                        and r["planner"] == label and r["seed"] == 1][0]
                with self.subTest(seed=SEED, world=g["world"], planner=label):
                    self.assertEqual((ln["seed"], ln["run_id"]), (1, want["run_id"]))
                    self.assertEqual(ln["map_bytes"], [p["map_bytes"] for p in want["progress"]])
                    self.assertEqual(ln["frame_ms"], [p["frame_ms"] for p in want["progress"]])
                    if label == "hitmap":
                        self.assertEqual(ln["corrections"], [0.5 * i for i in CORRECTION_FRAMES])
                        self.assertEqual(ln["active_bytes"], [p["active_bytes"] for p in want["progress"]])
                    else:
                        self.assertEqual(ln["corrections"], [])
                        self.assertIsNone(ln["active_bytes"])  # drawn for HiTMap only
            # gem_costmap grows to 40 MB from 0.25 MB for hitmap: log scale.
            self.assertTrue(memory.memory_log_scale(g["lines"]))

    def test_memory_series_given_seed_and_linear_scale(self):
        groups, _ = memory.memory_series(self.conn, seed=3, experiment="paper_ablation")
        self.assertEqual(len(groups), 6)
        for g in groups:
            self.assertEqual(g["lines"]["hitmap"]["seed"], 3)
            # 250 kB growing by 10 kB per frame over 20 frames: ratio 1.76, linear.
            self.assertFalse(memory.memory_log_scale(g["lines"]))
        _, notes = memory.memory_series(self.conn, seed=99, experiment="paper_ablation")
        self.assertEqual(len(notes), 6)
        self.assertIn("no run with seed 99", notes[0])

    # --- drawing ---------------------------------------------------------------------------------

    def test_group_counts(self):
        groups, _ = memory.memory_series(self.conn)
        self.assertEqual(len(groups), 6 + 2 + 3)  # one per (experiment, world, parameter set)
        self.assertEqual(len(planners.planner_stats(self.conn)), 5)  # worlds
        self.assertEqual(len(ablation.ablation_cells(self.conn)), 1)

    def test_each_kind_writes_pngs(self):
        # Filtered to a few figures each: drawing is the slow part of this test.
        out = self.out_dir("kinds")
        paths, skipped = [], []
        for kind, opts in (("memory", {"experiment": "paper_planners"}), ("ablation", {}),
                           ("planners", {"experiment": "paper_planners"}), ("scaling", {})):
            p, s = quiet(plotlib.run, self.conn, out, [kind], opts)
            paths += p
            skipped += s
        self.assertEqual(skipped, [])
        self.assertEqual([os.path.basename(p) for p in paths], [
            "memory_paper_planners_scene_bugtrap_default.png", "memory_paper_planners_scene_rooms_default.png",
            "ablation_scene_bugtrap.png", "planners_scene_bugtrap.png", "planners_scene_rooms.png",
            "scaling_paper_scaling.png"])
        self.assert_pngs(paths)

    def test_cli_prints_paths_and_json(self):
        out = self.out_dir("cli")
        p = run_cli("--db", self.db, "--out", out, "--kind", "ablation", "--kind", "scaling")
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.strip().splitlines()
        result = json.loads(lines[-1])
        self.assertEqual(result["skipped"], [])
        self.assertEqual([os.path.basename(x) for x in result["plots"]],
                         ["ablation_scene_bugtrap.png", "scaling_paper_scaling.png"])
        for path in result["plots"]:
            self.assertIn(f"wrote {path}", lines)
        self.assert_pngs(result["plots"])

    # --- bad input and missing columns ------------------------------------------------------

    def test_bad_db_exit_2(self):
        out = self.out_dir("bad")
        missing = os.path.join(self.tmp, "missing.db")
        garbage = os.path.join(self.tmp, "garbage.db")
        with open(garbage, "w") as f:
            f.write("this is not an SQLite database, it is text\n" * 20)
        empty_sqlite = os.path.join(self.tmp, "other.db")
        c = sqlite3.connect(empty_sqlite)
        c.execute("CREATE TABLE t (a INTEGER)")
        c.commit()
        c.close()
        for path, what in ((missing, "no such file"), (garbage, "not an SQLite database"),
                           (empty_sqlite, "no table 'runs'")):
            with self.subTest(path=path):
                p = run_cli("--db", path, "--out", out)
                self.assertEqual(p.returncode, 2)
                err = p.stderr.strip().splitlines()
                self.assertEqual(len(err), 1, p.stderr)
                self.assertIn(path, err[0])
                self.assertIn(what, err[0])
                self.assertEqual(p.stdout, "")
        self.assertFalse(os.path.exists(missing))  # never created

    def test_legacy_schema_skips_sweeps(self):
        # Today's `hitmap navigate` run.log: no parameter columns, runs.seed or progress.correction.
        runs = [r for r in generate_runs() if r["experiment"] == "paper_planners" and r["world"] == "scene:bugtrap"]
        db = os.path.join(self.tmp, "legacy.db")
        make_db(db, runs, legacy=True)
        conn = plotlib.open_db(db)
        paths, skipped = quiet(plotlib.run, conn, self.out_dir("legacy"), list(plotlib.KINDS), {})
        kinds = {s["kind"]: s["why"] for s in skipped}
        self.assertIn("param_hitmap_w_d", kinds["ablation"])
        self.assertIn("param_world_size_m", kinds["scaling"])
        self.assertIn("correction", kinds["memory"])
        names = sorted(os.path.basename(p) for p in paths)
        self.assertEqual(names, ["memory_scene_bugtrap_default.png", "planners_scene_bugtrap.png"])
        self.assert_pngs(paths)
        # The seed comes from experiments.seed: seed 1 is the chosen memory run.
        groups, _ = memory.memory_series(conn)
        conn.close()
        self.assertEqual({ln["seed"] for g in groups for ln in g["lines"].values()}, {1})
        self.assertEqual(sorted(groups[0]["lines"]), ["gem_costmap", "hitmap", "ompl_RRT"])

    def test_missing_columns_and_tables_are_skipped(self):
        runs = generate_runs()
        db = os.path.join(self.tmp, "noprogress.db")
        make_db(db, runs, omit={"progress", "runs.reversals", "runs.frame_ms_p50"})
        conn = plotlib.open_db(db)
        paths, skipped = quiet(plotlib.run, conn, self.out_dir("noprogress"), list(plotlib.KINDS),
                               {"experiment": "paper_ablation"})
        conn.close()
        whys = [(s["kind"], s["why"]) for s in skipped]
        self.assertIn(("memory", "database has no table 'progress'"), whys)
        self.assertIn(("scaling", "database has no table 'progress'"), whys)
        self.assertTrue(any(k == "ablation" and "reversals" in w for k, w in whys), whys)
        self.assertTrue(any(k == "planners" and "frame_ms_p50" in w for k, w in whys), whys)
        names = sorted(os.path.basename(p) for p in paths)
        # ablation is drawn without the reversals panel, planners without the frame-time panel.
        self.assertEqual(names, ["ablation_scene_bugtrap.png", "planners_scene_bugtrap.png"])
        # A swept column the user names that does not exist.
        p = run_cli("--db", self.db, "--out", self.out_dir("nox"), "--kind", "ablation", "--x", "param_nope")
        self.assertEqual(p.returncode, 0, p.stderr)
        result = json.loads(p.stdout.strip().splitlines()[-1])
        self.assertEqual(result, {"plots": [], "skipped": [
            {"kind": "ablation", "why": "table 'experiments' has no column 'param_nope'"}]})


if __name__ == "__main__":
    unittest.main()
