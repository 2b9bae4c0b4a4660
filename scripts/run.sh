#!/usr/bin/env bash
# The main job: installs what is missing, builds Release, and renders every procedural scene and every
# world in ../shared/data to results/worlds/ (PNG per world, world info JSON, and an index).
# Later issues turn this into the paper reproduction.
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
[[ $failures -eq 0 ]]
