#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for FUZZ_SECONDS.
#   scripts/fuzz.sh                  # every target, 60 s each
#   FUZZ_SECONDS=300 scripts/fuzz.sh pcd octomap
# Seeds: fuzz/corpus/<target>/ (read only); the growing corpus lives in build-fuzz/corpus/<target>/.
# Crash, leak, timeout and out-of-memory inputs go to fuzz/findings/<target>-*; the exit code is 1 if any.
# Env: FUZZ_SECONDS (60), FUZZ_JOBS (build parallelism, 1), FUZZ_RSS_MB (2048), FUZZ_MALLOC_MB (1024: one
# allocation above this is a finding), FUZZ_TIMEOUT_S (10 per input).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=$root/build-fuzz
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-1}
rss_mb=${FUZZ_RSS_MB:-2048}
malloc_mb=${FUZZ_MALLOC_MB:-1024}
timeout_s=${FUZZ_TIMEOUT_S:-10}

# target:max_len (bytes): enough for the seeds' structure, small enough to mutate quickly.
all="sdf:8192 mapserver_yaml:1024 mapserver_pgm:4096 movingai_map:4096 movingai_scen:2048 pcd:8192 octomap:4096
param_yaml:4096 experiment_yaml:2048"
selected=()
if [[ $# -gt 0 ]]; then
  for want in "$@"; do
    found=""
    for t in $all; do [[ ${t%%:*} == "$want" ]] && found=$t; done
    [[ -n $found ]] || { echo "fuzz.sh: unknown target '$want' (known: $(for t in $all; do printf '%s ' "${t%%:*}"; done))" >&2; exit 2; }
    selected+=("$found")
  done
else
  for t in $all; do selected+=("$t"); done
fi

if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHITMAP_BUILD_FUZZERS=ON \
    -DHITMAP_BUILD_TESTS=OFF -DHITMAP_BUILD_BENCHMARKS=OFF > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 2; }
fi
targets=()
for t in "${selected[@]}"; do targets+=("${t%%:*}_fuzzer"); done
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

mkdir -p fuzz/findings
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
rows=()
for t in "${selected[@]}"; do
  name=${t%%:*}
  max_len=${t##*:}
  work=$build/corpus/$name
  log=$build/fuzz-$name.log
  mkdir -p "$work"
  before=$(find fuzz/findings -maxdepth 1 -name "$name-*" | wc -l)
  echo "== $name: ${seconds}s, max_len $max_len (log: ${log#"$root"/})"
  (cd "$build" && "./fuzz/${name}_fuzzer" "$work" "$root/fuzz/corpus/$name" -max_total_time="$seconds" \
     -max_len="$max_len" -rss_limit_mb="$rss_mb" -malloc_limit_mb="$malloc_mb" -timeout="$timeout_s" \
     -artifact_prefix="$root/fuzz/findings/$name-" -print_final_stats=1) > "$log" 2>&1 || true
  after=$(find fuzz/findings -maxdepth 1 -name "$name-*" | wc -l)
  crashes=$((after - before))
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  corpus=$(find "$work" -type f | wc -l)
  [[ $crashes -gt 0 ]] && failed=1 && grep -m3 -E 'ERROR|runtime error|terminate|==[0-9]+==' "$log" | sed 's/^/   /' || true
  rows+=("$(printf '%-16s %12s %8s %8s' "$name" "${execs:-?}" "$crashes" "$corpus")")
done

printf '\n%-16s %12s %8s %8s\n' target executions crashes corpus
for r in "${rows[@]}"; do echo "$r"; done
if [[ $failed -ne 0 ]]; then
  echo "fuzz.sh: crash inputs in fuzz/findings/ (logs in build-fuzz/fuzz-<target>.log)" >&2
  exit 1
fi
