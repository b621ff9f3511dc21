#!/usr/bin/env bash
# The thesis's Part II closed loops (Figures 6.2-6.6 and 7.1) reproduced with
# `tfsim state`, and docs/convex-loops.md written from the runs' summaries.
# Runs, in runs/state/: the controllers synthesised by tfgen (ctl/), then
#   fig6_2_linear / fig6_2   the LMI pendulum (Example 6.1) on (6.9)-(6.10) and on (6.7)-(6.8)
#   pendulum_poles           its equilibrium's eigenvalues (a portrait of one start per side, linearised)
#   pendulum_basin           the initial angles the LMI controller still catches (nonlinear)
#   fig6_3 / fig6_4          Examples 6.2 / 6.3 without control: portraits and the exceptional trajectories
#   fig6_5                   Example 6.4: the portrait and the run from (5, -5)
#   fig6_6                   Example 6.5, the rigid body, from (-1, 1, 0, -1, 2, -3)
#   fig7_1                   Example 7.3 from (1, 0), p = 0.7, 0.9, 1.1, 1.3, and its portrait
#   basin6_4, basin7_3       the basin Monte Carlo over [-3, 3]^2 (10 000 and 3 x 2 000 samples)
# Figures copied to docs/figures/state_*.png.
# Usage: scripts/state_report.sh [BUILD_DIR]   (default build)
# Environment (tests/docs_stale.sh): TFGEN_DOCS_DIR, TFGEN_RUNS_DIR as in building_report.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tfgen=$build/codegen/tfgen tfsim=$build/runtime/tfsim
out=${TFGEN_RUNS_DIR:-runs/state}
docs=${TFGEN_DOCS_DIR:-docs}
fig=$docs/figures
ex=examples/convex
mkdir -p "$out/ctl" "$fig"
for e in ex6_4 ex6_5 ex7_3; do "$tfgen" sos "$ex/$e.json" --out "$out/ctl/$e" >/dev/null; done
"$tfgen" lmi "$ex/pendulum.json" --objective feasibility --out "$out/ctl/pendulum" >/dev/null

run() {  # NAME tfsim-state arguments...
  local name=$1; shift
  rm -rf "${out:?}/$name"
  "$tfsim" state "$@" --quiet --out "$out/$name"
}
pend="$ex/pendulum.json --controller $out/ctl/pendulum/pendulum.hpp"
run fig6_2_linear $pend --linearised --x0 0.1,-2,0.2,-0.4 --t-end 30
run fig6_2 $pend --x0 0.1,-2,0.2,-0.4 --t-end 30
run pendulum_poles $pend --linearised --x0 0,0,0,0 --portrait x1=-1:1,x2=-1:1 --portrait-points 1 --t-end 1 --no-plots
run pendulum_basin $pend --basin x3=-1.5:1.5 --samples 601 --t-end 20 --x0 0,0,0,0
exc="2,0;2.5,0;4,0;1.9,0;3,0.1;-3,3;5,1;0,-4"
run fig6_3 $ex/ex6_2.json --portrait x1=-4:4,x2=-4:4 --x0 "$exc" --t-end 30
run fig6_4 $ex/ex6_3.json --portrait x1=-4:4,x2=-4:4 --x0 "$exc" --t-end 30
run fig6_5 $ex/ex6_4.json --controller $out/ctl/ex6_4/ex6_4.hpp --portrait x1=-6:6,x2=-6:6 --x0 5,-5 --t-end 40
run fig6_6 $ex/ex6_5.json --controller $out/ctl/ex6_5/ex6_5.hpp --x0=-1,1,0,-1,2,-3 --t-end 60
run fig7_1 $ex/ex7_3.json --controller $out/ctl/ex7_3/ex7_3.hpp --x0 1,0 --param p=0.7,0.9,1.1,1.3 --portrait x1=-2:2,x2=-2:2 --t-end 20
run basin6_4 $ex/ex6_4.json --controller $out/ctl/ex6_4/ex6_4.hpp --basin x1=-3:3,x2=-3:3 --samples 10000 --seed 1 --t-end 40
run basin6_4_20s $ex/ex6_4.json --controller $out/ctl/ex6_4/ex6_4.hpp --basin x1=-3:3,x2=-3:3 --samples 10000 --seed 1 --t-end 20 --no-plots
run basin7_3 $ex/ex7_3.json --controller $out/ctl/ex7_3/ex7_3.hpp --basin x1=-3:3,x2=-3:3 --samples 2000 --seed 1 --t-end 40

cp "$out/fig6_2_linear/run_01/response.png" "$fig/state_fig6_2_linear.png"
cp "$out/fig6_2/run_01/response.png" "$fig/state_fig6_2.png"
cp "$out/pendulum_basin/basin_01.png" "$fig/state_pendulum_basin.png"
cp "$out/fig6_3/portrait_01.png" "$fig/state_fig6_3.png"
cp "$out/fig6_4/portrait_01.png" "$fig/state_fig6_4.png"
cp "$out/fig6_5/portrait_01.png" "$fig/state_fig6_5.png"
cp "$out/fig6_6/run_01/response.png" "$fig/state_fig6_6.png"
cp "$out/fig7_1/phase.png" "$fig/state_fig7_1.png"
cp "$out/basin6_4/basin_01.png" "$fig/state_basin6_4.png"
cp "$out/basin7_3/basin_01.png" "$fig/state_basin7_3_p07.png"
/usr/bin/python3 scripts/state_page.py "$out" > "$docs/convex-loops.md"
