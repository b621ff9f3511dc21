#!/usr/bin/env bash
# Builds everything and runs all tests (after scripts/setup.sh --tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTFGEN_BUILD_TESTS=ON -DTFGEN_BUILD_BENCH=ON >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
