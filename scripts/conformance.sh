#!/usr/bin/env bash
# The conformance matrix of issue 5: every registered planner on every procedural scene and the SDF worlds of
# ../shared/data, over two seeds (test/conformance/ConformanceTest.cpp). Builds, runs the ctest label
# `conformance` on all cores, and writes results/conformance/runs.jsonl (one line per run) and summary.md
# (success rates per planner and world). Exit status: ctest's (non-zero when a run broke a requirement).
# Usage: scripts/conformance.sh [ctest -R filter]      Environment: HITMAP_JOBS (default: number of cores);
# HITMAP_CONFORMANCE_LARGE=1 also runs the global-map planners in scene:large (about 30 min each, skipped otherwise).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
out="$root/results/conformance"
mkdir -p "$out"
: > "$out/runs.jsonl"
filter=()
if [[ $# -gt 0 ]]; then filter=(-R "$1"); fi
status=0
(cd "$root/build" && HITMAP_CONFORMANCE_OUT="$out/runs.jsonl" \
  ctest -L conformance -j "${HITMAP_JOBS:-$(nproc)}" --timeout 3600 --output-on-failure "${filter[@]}" \
  > "$out/ctest.log" 2>&1) || status=$?
python3 "$root/scripts/conformance_summary.py" "$out/runs.jsonl" > "$out/summary.md"
cat "$out/summary.md"
tail -n 3 "$out/ctest.log"
exit $status
