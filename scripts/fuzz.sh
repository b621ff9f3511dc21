#!/usr/bin/env bash
# Runs every fuzz target of the sanitizer build (scripts/sanitize.sh builds
# it; docs/testing.md) for a bounded time, and fails on a finding: a crash,
# a sanitizer report, an exception the parser must not throw, an input
# slower than TFGEN_FUZZ_TIMEOUT, or more memory than 2 GB. The corpus of a
# target starts from the project's own files (examples/, tests/, the PEER
# records of TFGEN_GROUND_MOTIONS, tests/fuzz/seeds) and its regressions.
#   TFGEN_FUZZ_SECONDS  seconds per target (default 60)
#   TFGEN_FUZZ_TIMEOUT  seconds one input may take (default 10)
#   TFGEN_FUZZ_SEED     libFuzzer's seed (default 1: a CI run explores the same inputs first)
#   TFGEN_FUZZ_TARGETS  the targets (default all five)
#   TFGEN_GROUND_MOTIONS the PEER .AT2 records (default ../shared/data/ground-motions)
#   TFGEN_ASAN_BUILD    the sanitizer build (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${TFGEN_ASAN_BUILD:-build-asan}
secs=${TFGEN_FUZZ_SECONDS:-60}
timeout=${TFGEN_FUZZ_TIMEOUT:-10}
seed=${TFGEN_FUZZ_SEED:-1}
targets=${TFGEN_FUZZ_TARGETS:-convex_problem strict_problem certificate at2 shard}
motions=${TFGEN_GROUND_MOTIONS:-$src/../shared/data/ground-motions}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DTFGEN_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTFGEN_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done)

seeds() {  # the seed files of target $1
  case $1 in
    convex_problem) ls "$src"/examples/convex/*.json ;;
    strict_problem) ls "$src"/examples/strict/*.json "$src"/tests/strict/*.json ;;
    at2) ls "$motions"/*.AT2 2>/dev/null || echo "fuzz.sh: no PEER records in $motions (TFGEN_GROUND_MOTIONS)" >&2 ;;
  esac
  ls "$src"/tests/fuzz/seeds/"$1"/* "$src"/tests/fuzz/regressions/"$1"/* 2>/dev/null || true
}

export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$src/tests/fuzz/lsan.supp:print_suppressions=0"
failed=()
for t in $targets; do
  work=$build/fuzz/$t
  mkdir -p "$work/corpus" "$work/findings"
  seeds "$t" | while read -r f; do cp "$f" "$work/corpus/"; done
  start=$(date +%s)
  rc=0
  "$build/tests/fuzz/fuzz_$t" -seed="$seed" -max_total_time="$secs" -timeout="$timeout" -rss_limit_mb=2048 -max_len=65536 \
    -dict="$src/tests/fuzz/json.dict" -artifact_prefix="$work/findings/" -print_final_stats=1 \
    "$work/corpus" >"$work/log" 2>&1 || rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || echo '?')
  if [ $rc -ne 0 ]; then
    echo "fuzz $t: FINDING after $(( $(date +%s) - start )) s (exit $rc): $(ls "$work/findings")"
    grep -E 'ERROR|finding|runtime error|SUMMARY' "$work/log" | head -5
    failed+=("$t")
  else
    echo "fuzz $t: $runs inputs in $(( $(date +%s) - start )) s, no finding (corpus $(ls "$work/corpus" | wc -l) files)"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs in $build/fuzz/TARGET/findings, logs beside them)"
  exit 1
fi
