#!/usr/bin/env bash
# The sanitizer build (docs/testing.md): clang with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DTFGEN_SANITIZE=ON; a finding aborts the
# test) in build-asan, then the unit tests and the fast command-line tests
# under it. The same build links the fuzz targets (scripts/fuzz.sh).
#   TFGEN_ASAN_BUILD  the build directory (default build-asan)
#   TFGEN_ASAN_TESTS  the CTest names to run (a regex; default below)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TFGEN_ASAN_BUILD:-build-asan}
tests=${TFGEN_ASAN_TESTS:-'^(unit|cli_errors|strict_errors|strict_loop|fuzz_regressions)$'}
# Findings abort (UBSan: -fno-sanitize-recover=all); leaks are findings too.
# GiNaC and CLN are not instrumented (ASan works beside them); the leak
# suppressions (tests/fuzz/lsan.supp) name only allocations inside them.
# Set before the build: it runs the instrumented tfgen (the test headers).
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DTFGEN_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTFGEN_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)" --target tfgen tfsim tfgen_tests tfgen_strict_loop_tests fuzz_replays
[ "${1:-}" = "--build-only" ] && exit 0
ctest --test-dir "$build" -R "$tests" --output-on-failure -j"$(nproc)"
