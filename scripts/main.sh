#!/usr/bin/env bash
# The main job for n = rho = 3 (the thesis's Chapter 2/5 plant, a0 = 0 known):
# generate the controller, compile it, simulate the closed loop, report.
set -euo pipefail
cd "$(dirname "$0")/.."
# The tests and benchmarks are not configured: their packages come with
# scripts/setup.sh --tests (scripts/test.sh turns them on).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTFGEN_BUILD_TESTS=OFF -DTFGEN_BUILD_BENCH=OFF >/dev/null
cmake --build build -j"$(nproc)" --target tfgen tfsim tfgen_python  # tfgen_python: import tfgen (docs/python.md)
out=runs/main
mkdir -p "$out"
echo "== generate: tfgen --n 3 --rho 3 --known a0=0 --out $out/ctl"
build/codegen/tfgen --n 3 --rho 3 --known a0=0 --out "$out/ctl" --stats
for a1 in 5 -1; do
  echo "== compile + simulate: plant b0 / (s (s^2 + s + $a1)), kappa = 0.5, 20 s"
  build/runtime/tfsim --header "$out/ctl/tf_n3_m0.hpp" --plant b0=1,a2=1,a1="$a1" \
    --gains kappa=0.5 --t-end 20 --out "$out/a1_$a1"
done
echo "== report"
for a1 in 5 -1; do
  d=$out/a1_$a1
  echo "a1 = $a1: $d/summary.json, $d/trajectory.csv; plots $d/y_yr.png $d/u.png $d/z.png $d/V.png"
done
