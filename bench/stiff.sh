#!/usr/bin/env bash
# The stiff integrator (issue 14, docs/benchmarks.md "Stiff loops"): the
# thesis's Chapter 5 loop (n = rho = 3, a0 = 0 known, b0=1,a2=1,a1=5) at
# kappa = 2 over 4 s with tfsim --integrator adaptive (Dormand-Prince),
# rosenbrock and auto at several tolerances: wall time of the run itself
# (summary.json run.wall_seconds, best of 3), steps, simulated seconds per
# wall second, and the accuracy: max |y - y_ref| over the samples, y_ref
# from Dormand-Prince at rtol 1e-12. Then the n = rho = 4 loop of the
# issue with K(s) = (s + 1)^4 over 30 s with auto.
# Usage: bench/stiff.sh [build dir]   (prints Markdown)
set -euo pipefail
build=${1:-build}
tfsim=$build/runtime/tfsim
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=$tmp/cache
ch5=(--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=2 --t-end 4 --no-plots --quiet --max-wall 0 --max-steps 0)
"$tfsim" "${ch5[@]}" --integrator adaptive --rtol 1e-12 --atol 1e-15 --out "$tmp/ref"
run() {  # NAME tfsim options: best of 3 by run.wall_seconds, into $tmp/NAME
  local name=$1; shift
  for rep in 1 2 3; do
    "$tfsim" "${ch5[@]}" "$@" --out "$tmp/$name.$rep" || true
  done
  $py - "$tmp" "$name" <<'PY'
import json, os, sys, shutil
tmp, name = sys.argv[1], sys.argv[2]
best = min((json.load(open(f"{tmp}/{name}.{r}/summary.json"))["run"]["wall_seconds"], r) for r in (1, 2, 3))[1]
shutil.copytree(f"{tmp}/{name}.{best}", f"{tmp}/{name}")
PY
}
row() {  # NAME LABEL [DP NAME for the ratio]
  $py - "$tmp" "$@" <<'PY'
import csv, json, sys
tmp, name, label = sys.argv[1:4]
s = json.load(open(f"{tmp}/{name}/summary.json"))
y = [float(r["y"]) for r in csv.DictReader(open(f"{tmp}/{name}/trajectory.csv"))]
yr = [float(r["y"]) for r in csv.DictReader(open(f"{tmp}/ref/trajectory.csv"))]
err = max(abs(a - b) for a, b in zip(y, yr)) if len(y) == len(yr) else float("nan")
w, run = s["run"]["wall_seconds"], s["run"]
ratio = ""
if len(sys.argv) > 4:
    dp = json.load(open(f"{tmp}/{sys.argv[4]}/summary.json"))["run"]["wall_seconds"]
    ratio = f"{dp / w:.1f}x"
sw = s["integrator"].get("switch")
used = s["integrator"]["used"] + (f" (switch at t = {sw['t']:.2g} s)" if sw else "")
print(f"| {label} | {used} | {w:.3f} s | {run['steps']} | {run['t_stop'] / w:.0f} | {err:.1e} | {ratio} |")
PY
}
echo "| run (kappa = 2, 4 s) | method used | wall | steps | sim s / wall s | max abs(y - y_ref) | DP / this |"
echo "|---|---|---|---|---|---|---|"
for tol in 1e-6 1e-8 1e-10; do
  run dp$tol --integrator adaptive --rtol $tol --atol 1e-12
  run ros$tol --integrator rosenbrock --rtol $tol --atol 1e-12
  run auto$tol --integrator auto --rtol $tol --atol 1e-12
  row dp$tol "adaptive, rtol $tol"
  row ros$tol "rosenbrock, rtol $tol" dp$tol
  row auto$tol "auto, rtol $tol" dp$tol
done
echo
echo "| n = rho = 4 loop, K(s) = (s+1)^4, kappa = 0.5 | status | t reached | wall | steps | fastest pole (when) | V increased |"
echo "|---|---|---|---|---|---|---|"
for plant in b0=2,a3=1,a2=0,a1=-1,a0=0.5 b0=1,a3=1,a2=3,a1=2; do
  known=(); [ "$plant" = b0=1,a3=1,a2=3,a1=2 ] && known=(--known a0=0)
  "$tfsim" --n 4 --rho 4 "${known[@]}" --plant $plant --gains kappa=0.5 --k 4,6,4,1 --t-end 30 --no-plots --quiet \
    --out "$tmp/r4_$plant" 2>/dev/null || true
  $py - "$tmp/r4_$plant/summary.json" "$plant" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["poles"]["fastest"]
print(f"| {sys.argv[2]} | {s['status']} | {s['run']['t_stop']:.3g} s | {s['run']['wall_seconds']:.1f} s | {s['run']['steps']} "
      f"| {f['pole'][0]:.3g} 1/s (t = {f['t']:.3g} s) | {s['lyapunov']['V_increased']} |")
PY
done
