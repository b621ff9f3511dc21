#!/usr/bin/env bash
# The main job for n = rho = 3 (the thesis's Chapter 2/5 plant, a0 = 0 known):
# generate the controller, compile it, simulate the closed loop, report.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target tfgen closed_loop
out=runs/main
mkdir -p "$out"
echo "== generate: tfgen --n 3 --rho 3 --known a0=0 --out $out/ctl"
build/codegen/tfgen --n 3 --rho 3 --known a0=0 --out "$out/ctl" --stats
echo "== compile: the generated header with -O2 into the closed-loop simulator"
g++ -std=c++17 -O2 -Wall -Wextra -Werror -DTFGEN_CONTROLLER_HEADER="\"tf_n3_m0.hpp\"" \
    -DTFGEN_CONTROLLER_NS=tf_n3_m0 -I"$out/ctl" examples/closed_loop.cpp -o "$out/closed_loop"
for a1 in 5 -1; do
  echo "== simulate: plant b0 / (s (s^2 + s + $a1)), kappa = 0.5, RK4 dt = 1e-3, 20 s"
  "$out/closed_loop" --a1 "$a1" --csv "$out/trajectory_a1_$a1.csv"
done
echo "== report: trajectories in $out/trajectory_a1_*.csv (columns t,y,yr,u,z1,z2,z3,V)"
