#!/usr/bin/env bash
# Configures and builds HiTMap. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Environment: HITMAP_BUILD_TYPE (default Release), HITMAP_JOBS (default: number of cores).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-"$root/build"}
shift || true
jobs=${HITMAP_JOBS:-$(nproc)}
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="${HITMAP_BUILD_TYPE:-Release}" "$@" > "$build_dir.configure.log" 2>&1 || {
  cat "$build_dir.configure.log" >&2
  echo "build: cmake configure failed" >&2
  exit 1
}
cmake --build "$build_dir" -j "$jobs"
