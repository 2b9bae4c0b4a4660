#!/usr/bin/env python3
"""Markdown table of `hitmap navigate` runs: one row per summary.json given on the command line."""
import json
import sys


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def main(paths):
    rows = [json.load(open(p)) for p in paths]
    rows.sort(key=lambda j: (j["planner"] != "hitmap", j["planner"]))
    print("| planner | result | frames | path (m) | optimal (m) | path / optimal | heading reversals | "
          "peak map bytes | frame ms p50 | real-time factor |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for j in rows:
        opt, path = j.get("optimal_length_m"), j.get("path_length_m")
        ratio = path / opt if opt and path is not None else None
        rtf = j["sim_time_s"] / j["wall_time_s"] if j.get("wall_time_s") else None
        print(f"| {j['planner']} | {j['termination']} | {j['frames']} | {fmt(path, '.1f')} | {fmt(opt, '.1f')} | "
              f"{fmt(ratio, '.2f')} | {j['reversals']} | {j['map_bytes_peak']} | {fmt(j['frame_ms_p50'], '.2f')} | "
              f"{fmt(rtf, '.0f')} |")


if __name__ == "__main__":
    main(sys.argv[1:])
