#!/usr/bin/env bash
# Builds everything and runs all tests (after scripts/setup.sh --tests).
set -euo pipefail
cd "$(dirname "$0")/.."
# One file per translation unit: the tests are not yet checked as a unity
# build (scripts/main.sh's unity build in the same build/ is turned off).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTFGEN_BUILD_TESTS=ON -DTFGEN_BUILD_BENCH=ON \
  -DCMAKE_UNITY_BUILD=OFF -DTFGEN_PCH=OFF >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
