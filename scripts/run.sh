#!/usr/bin/env bash
# The main job, the paper reproduction (issue 6): installs what is missing, builds Release, runs the three paper
# experiments with `hitmap bench` (experiments/paper_bugtrap.yaml, paper_lowwall.yaml, paper_campus.yaml) into
# results/paper/<experiment>/, loads their OMPL logs into one database (results/paper/paper.db, Planner Arena's
# format), draws the plots (results/paper/plots/) and prints the table (results/paper/summary.md).
# A second call resumes: finished runs are not run again. JOBS=N sets the runs at once (default 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
mkdir -p "$root/build"
"$root/scripts/build.sh" "$root/build" > "$root/build.log" 2>&1 || { tail -40 "$root/build.log" >&2; exit 1; }
hitmap="$root/build/bin/hitmap"
out="$root/results/paper"
mkdir -p "$out"
start=$(date +%s)

logs=()
for experiment in paper_bugtrap paper_lowwall paper_campus; do
  echo "run: $experiment"
  "$hitmap" bench "$root/experiments/$experiment.yaml" --jobs "${JOBS:-2}" --out "$out/$experiment" \
      > "$out/$experiment.json"
  while IFS= read -r log; do logs+=("$log"); done < <(find "$out/$experiment/logs" -name '*.log' | sort)
done

db="$out/paper.db"
rm -f "$db.tmp"
ompl_benchmark_statistics "${logs[@]}" -d "$db.tmp" > "$out/ompl_benchmark_statistics.log"
mv "$db.tmp" "$db"
/usr/bin/python3 "$root/scripts/plots.py" --db "$db" --out "$out/plots" > "$out/plots.log"
/usr/bin/python3 "$root/scripts/bench_table.py" "$db" > "$out/summary.md.tmp"
mv "$out/summary.md.tmp" "$out/summary.md"
cat "$out/summary.md"
echo "run: database $db (ompl_benchmark_statistics; Planner Arena reads it), plots in $out/plots/, runs in"
echo "     $out/<experiment>/runs/ (summary.json, frames.csv, map.png), $(( $(date +%s) - start )) s"
