#!/usr/bin/env bash
# Soak run (issue 7; not in the default suite): a long drifted patrol round the ring road of the `large` scene with
# place recognition (a loop closure every lap), then a report of what must hold: no crash, no collision, active
# memory bounded, stored memory against the explored area. The waypoints move with the loop corrections
# (controller.goal_follows_corrections): left in the drifting odometry frame, the robot stops where it believes a
# corner is, metres from the true one, after a few laps. A patrol drives past every place once a lap; the local
# area leaves out an earlier lap's submap that a later one covers (map.local_area.skip_covered, 120 m of travel on).
# The seen mask forgets the tiles no frame touched for 4000 frames (map.seen_forget_frames; about 1.3 laps at 100 m):
# it is kept in the drifting odometry frame, where the laps come back at other coordinates.
# Usage: scripts/soak.sh [FRAMES] [SIZE_M] [OUT] [--set KEY=VALUE ...] (defaults 20000 frames, 100 m, results/soak;
# the --set options go to `hitmap navigate` after the soak's own). Needs the build (scripts/build.sh build).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
frames=${1:-20000}
size=${2:-100}
out=${3:-$root/results/soak}
far=$(awk -v s="$size" 'BEGIN { print s - 3 }')
via=()
for lap in $(seq 1 40); do  # more laps than the frames allow: the run ends by timeout, mid-patrol
  via+=(--via "$far,3" --via "$far,$far" --via "3,$far" --via "3,3")
done
mkdir -p "$out"
start=$(date +%s)
"$root/build/bin/hitmap" navigate --world "scene:large?size_m=$size" --start 3,3,0 "${via[@]}" --goal "$far,3" \
  --max-frames "$frames" --set episode.place_recognition=true --set episode.drift.trans_noise_per_m=0.01 \
  --set episode.drift.rot_noise_per_m=0.002 --set episode.goal_tolerance_m=1.5 --set episode.stuck_window_s=120 \
  --set controller.goal_follows_corrections=true --set map.seen_forget_frames=4000 "${@:4}" \
  --out "$out" > "$out/stdout.txt"
echo "soak: $(( $(date +%s) - start )) s of wall time"
/usr/bin/python3 "$root/scripts/soak_report.py" "$out"
