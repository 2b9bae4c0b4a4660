#!/usr/bin/env bash
# The main job: installs what is missing, builds Release, renders every procedural scene and every world in
# ../shared/data to results/worlds/ (PNG per world, world info JSON, and an index), then runs the paper's bug
# trap with every planner (hitmap navigate, seed 1) into results/bugtrap/<planner>/ (summary.json, frames.csv,
# map.png, run.log) and tabulates them in results/bugtrap/summary.md.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
mkdir -p "$root/build"
"$root/scripts/build.sh" "$root/build" > "$root/build.log" 2>&1 || { tail -40 "$root/build.log" >&2; exit 1; }
hitmap="$root/build/bin/hitmap"
out="$root/results/worlds"
mkdir -p "$out"
data="$root/../shared/data"

worlds=()
for scene in bugtrap lowwall rooms campus forest slopes large; do worlds+=("scene:$scene"); done
if [[ -d "$data" ]]; then
  while IFS= read -r f; do worlds+=("$f"); done < <(find "$data" \( -name '*.world' -o -name '*.yaml' \
      -o -name '*.map' -o -name '*.pcd' -o -name '*.bt' \) | sort)
else
  echo "run: $data not found; rendering the procedural scenes only" >&2
fi

index="$out/index.jsonl.tmp"
: > "$index"
failures=0
for w in "${worlds[@]}"; do
  name=$(basename "${w#scene:}")
  name=${name%.*}
  start=$(date +%s.%N)
  if json=$("$hitmap" world render "$w" --out "$out/$name.png" 2> "$out/$name.stderr"); then
    secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
    echo "$json" | tail -n 1 > "$out/$name.json"
    echo "$json" | tail -n 1 >> "$index"
    printf '  %-28s %6ss  %s\n' "$name" "$secs" "$out/$name.png"
  else
    failures=$((failures + 1))
    echo "  $name: FAILED ($(tail -n 1 "$out/$name.stderr"))" >&2
  fi
done
mv "$index" "$out/index.jsonl"
echo "run: ${#worlds[@]} worlds, $failures failed; pictures and JSON in $out"

# The bug trap, every planner (the paper's Fig. 5 comparison, DESIGN 6).
bug="$root/results/bugtrap"
mkdir -p "$bug"
for planner in hitmap gem_costmap frontier nbv aep ompl:RRTConnect example_greedy; do
  dir="$bug/${planner//:/_}"
  if "$hitmap" navigate --world scene:bugtrap --planner "$planner" --seed 1 --out "$dir" > "$dir.stdout" 2> "$dir.stderr"; then
    python3 -c "import json,sys; j=json.loads(open(sys.argv[1]).read().strip().splitlines()[-1]); print('  %-16s %-8s %5d frames %7.1f m  %s' % (j['planner'], j['termination'], j['frames'], j['path_length_m'], sys.argv[2]))" \
      "$dir.stdout" "$dir/map.png"
  else
    failures=$((failures + 1))
    echo "  bugtrap $planner: FAILED ($(tail -n 1 "$dir.stderr"))" >&2
  fi
done
python3 "$root/scripts/runs_table.py" "$bug"/*/summary.json > "$bug/summary.md"
echo "run: bug trap comparison in $bug/summary.md"
[[ $failures -eq 0 ]]
