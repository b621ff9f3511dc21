#!/usr/bin/env bash
# Basin Monte Carlo throughput (issue 13, docs/benchmarks.md "Part II in closed
# loop"): `tfsim state --basin` wall time for Example 6.4 (10 000 initial
# states in [-3, 3]^2, 20 s) and Example 6.5 (2 000 in [-1, 1]^6, 60 s), on 1
# and 2 threads, with the default Dormand-Prince method and with RK4 at
# dt = 0.01; beside it, in the same run, the peer bench/state_peer.py (SymPy
# lambdify + numpy RK4 at dt = 0.01, vectorised over the samples). Best of 3.
# Usage: bench/state.sh [build dir]   (prints Markdown)
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd); src=$here/..
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=$tmp/cache
for e in ex6_4 ex6_5; do "$build/codegen/tfgen" sos "$src/examples/convex/$e.json" --out "$tmp/$e" >/dev/null; done

now() { date +%s.%N; }
# best3 CMD...: the shortest wall time of 3 runs, in s
best3() {
  local best=1e9 t0 t1
  for rep in 1 2 3; do
    t0=$(now); "$@" >/dev/null; t1=$(now)
    best=$($py -c "print(min($best, $t1 - $t0))")
  done
  echo "$best"
}
basin() {  # EXAMPLE BOX SAMPLES T_END THREADS [integrator options]
  local e=$1 box=$2 n=$3 t=$4 th=$5; shift 5
  best3 "$build/runtime/tfsim" state "$src/examples/convex/$e.json" --controller "$tmp/$e/$e.hpp" --basin "$box" \
    --samples "$n" --t-end "$t" --threads "$th" --out "$tmp/run" --quiet --no-plots "$@"
}
row() {  # LABEL SAMPLES SECONDS [PEER_SECONDS]
  $py -c "import sys; n, s = int(sys.argv[2]), float(sys.argv[3]); p = sys.argv[4] if len(sys.argv) > 4 else ''
r = f'{float(p) / s:.1f}x' if p else ''
print(f'| {sys.argv[1]} | {n} | {s:.2f} s | {n / s:.0f} | ' + (f'{float(p):.2f} s | {r} |' if p else ' | |'))" "$@"
}
echo "| run | trajectories | wall | trajectories/s | peer wall (numpy RK4) | peer / tfsim |"
echo "|---|---|---|---|---|---|"
b64="x1=-3:3,x2=-3:3"
peer64=$($py "$here/state_peer.py" "$src/examples/convex/ex6_4.json" "$tmp/ex6_4/ex6_4.json" 10000 20 0.01 -3 3 | $py -c "import json,sys; print(json.load(sys.stdin)['seconds'])")
row "Example 6.4, 20 s, adaptive, 2 threads" 10000 "$(basin ex6_4 $b64 10000 20 2)"
row "Example 6.4, 20 s, adaptive, 1 thread" 10000 "$(basin ex6_4 $b64 10000 20 1)"
row "Example 6.4, 20 s, RK4 dt = 0.01, 2 threads" 10000 "$(basin ex6_4 $b64 10000 20 2 --integrator rk4 --dt 0.01)" "$peer64"
row "Example 6.4, 20 s, RK4 dt = 0.01, 1 thread" 10000 "$(basin ex6_4 $b64 10000 20 1 --integrator rk4 --dt 0.01)" "$peer64"
b65="w1=-1:1,w2=-1:1,w3=-1:1,psi1=-1:1,psi2=-1:1,psi3=-1:1"
peer65=$($py "$here/state_peer.py" "$src/examples/convex/ex6_5.json" "$tmp/ex6_5/ex6_5.json" 2000 60 0.01 -1 1 | $py -c "import json,sys; print(json.load(sys.stdin)['seconds'])")
row "Example 6.5, 60 s, adaptive, 2 threads" 2000 "$(basin ex6_5 $b65 2000 60 2)"
row "Example 6.5, 60 s, adaptive, 1 thread" 2000 "$(basin ex6_5 $b65 2000 60 1)"
row "Example 6.5, 60 s, RK4 dt = 0.01, 2 threads" 2000 "$(basin ex6_5 $b65 2000 60 2 --integrator rk4 --dt 0.01)" "$peer65"
