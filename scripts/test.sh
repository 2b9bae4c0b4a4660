#!/usr/bin/env bash
# Installs what is missing, builds (warnings as errors) and runs the whole test suite with ctest.
# Usage: scripts/test.sh [--sanitize]   (--sanitize: AddressSanitizer + UBSan build in build-asan/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"

build_dir="$root/build"
extra=(-DHITMAP_WERROR=ON)
if [[ "${1:-}" == "--sanitize" ]]; then
  build_dir="$root/build-asan"
  # Without -Werror: GCC's -fsanitize builds report false maybe-uninitialized warnings in <regex>/<functional>.
  # -O1 -g1 (line tables only): half the compile time of -O2 -g, and the reports still name file and line.
  extra=(-DHITMAP_SANITIZE=ON -DHITMAP_BUILD_BENCHMARKS=OFF
         "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")
  export HITMAP_BUILD_TYPE=RelWithDebInfo
fi
mkdir -p "$build_dir"
"$root/scripts/build.sh" "$build_dir" "${extra[@]}"
cd "$build_dir"
# The conformance matrix (label conformance, about an hour) has its own command: scripts/conformance.sh.
ctest --output-on-failure -j "${HITMAP_JOBS:-$(nproc)}" --timeout 600 -LE conformance
