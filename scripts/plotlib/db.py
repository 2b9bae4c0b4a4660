"""Opening the benchmark database and reading its schema; no matplotlib here, so a bad database is
refused without the cost of importing it."""
import os
import sqlite3


class BadInput(Exception):
    """The database cannot be used at all (missing, unreadable, not SQLite, no runs table): exit 2."""


class Skip(Exception):
    """This plot cannot be drawn from this database (missing column or no data); the message says why."""


def open_db(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    if not os.access(path, os.R_OK):
        raise BadInput(f"{path}: not readable")
    try:
        # mode=ro: never create or modify the file.
        conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        conn.row_factory = sqlite3.Row
        names = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.Error as e:
        raise BadInput(f"{path}: not an SQLite database ({e})")
    for table in ("runs", "experiments", "plannerConfigs"):
        if table not in names:
            raise BadInput(f"{path}: not a benchmark database (no table '{table}')")
    return conn


def tables(conn):
    return {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}


def columns(conn, table):
    return [r[1] for r in conn.execute(f"PRAGMA table_info({table})")]


def require(conn, table, cols):
    """Raise Skip naming the first of `cols` that `table` lacks."""
    if table not in tables(conn):
        raise Skip(f"database has no table '{table}'")
    have = set(columns(conn, table))
    for c in cols:
        if c not in have:
            raise Skip(f"table '{table}' has no column '{c}'")
