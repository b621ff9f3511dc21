#!/usr/bin/env bash
# The closed-loop runs of docs/strict-feedback.md ("Closed loop (tfsim strict)"):
# every examples/strict problem with `tfgen strict` + `tfsim strict`, and the
# textbook example's certainty-equivalence controllers (tests/strict_ref
# --ce) against tuning functions. Prints the table of the docs and writes
# docs/figures/strict_*.png.   Usage: scripts/strict_runs.sh [BUILD_DIR] [OUT_DIR]
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build}; out=${2:-$src/runs/strict}
tfgen=$build/codegen/tfgen; tfsim=$build/runtime/tfsim; ref=$build/tests/strict_ref
ex=$src/examples/strict; figs=$src/docs/figures
mkdir -p "$out"
declare -A args=(
  [kkk_x1sq]="--theta theta1=2 --reference sin:1,0.5 --t-end 40"
  [pendulum]="--theta gravity=9.81,friction=0.4 --reference sin:1,0.5+sin:0.5,2 --c 2 --gamma 5 --t-end 40"
  [dc_motor]="--theta friction=0.5,load=0.2 --reference step:1,0.5 --t-end 40")
row() {  # NAME LAW SUMMARY
  python3 - "$@" <<'PY'
import json, sys
name, law, f = sys.argv[1:]
s = json.load(open(f)); t = s['tracking']; l = s['lyapunov']; r = s['run']
e = t['max_abs_e_after_transient']
print(f"| {name} | {law} | {s['status']} | {r['t_reached']:.5g} | {r['evaluations']} | {r['wall_seconds']:.2f} | "
      f"{'—' if e is None else f'{e:.2g}'} | {t['final_abs_e']:.2g} | {l['V0']:.3g} → {l['V_end']:.2g} | "
      f"{'yes' if l['non_increasing'] else 'no'} | {l['identity']['error']:.1g} | {s['theta_hat']['max_abs']:.3g} |")
PY
}
echo "| example | law | status | t reached [s] | evaluations of x' | wall [s] | max \|e\| after 20 s | final \|e\| | V(0) → V(end) | V non-increasing | max \|V − V(0) + Q\| | max \|θ̂\| |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for e in kkk_x1sq pendulum dc_motor; do
  "$tfgen" strict "$ex/$e.json" --out "$out/gen/$e" >/dev/null
  "$tfsim" strict "$ex/$e.json" --controller "$out/gen/$e/$e.hpp" ${args[$e]} --out "$out/$e" --quiet
  row "$e" "tuning functions" "$out/$e/summary.json"
  cp "$out/$e/y_yr.png" "$figs/strict_${e}_y_yr.png"
done
mkdir -p "$out/ref"
"$ref" "$ex/kkk_x1sq.json" "$out/ref" --ce --gradient --name kkk_ceg
"$ref" "$ex/kkk_x1sq.json" "$out/ref" --ce --name kkk_ce
for ce in kkk_ceg kkk_ce; do
  "$tfsim" strict "$ex/kkk_x1sq.json" --controller "$out/ref/$ce.hpp" ${args[kkk_x1sq]} --out "$out/$ce" --quiet 2>/dev/null || true
done
row kkk_x1sq "CE, gradient θ̂̇ = Γ x₁² z₁" "$out/kkk_ceg/summary.json"
row kkk_x1sq "CE, θ̂̇ = Γ τ₃" "$out/kkk_ce/summary.json"
cp "$out/kkk_x1sq/theta_hat.png" "$figs/strict_kkk_x1sq_theta_hat.png"
cp "$out/kkk_x1sq/V.png" "$figs/strict_kkk_x1sq_V.png"
# The comparison: x1 and x3 of the three laws over the first 3 s.
cat >"$out/compare.gp" <<GP
set datafile separator ','
set terminal pngcairo size 900,600 noenhanced
set output '$figs/strict_kkk_ce_escape.png'
set multiplot layout 2,1 title "kkk_x1sq, theta = 2, theta_hat(0) = 0, sin:1,0.5: certainty equivalence escapes, tuning functions do not"
set grid
set xrange [0:3]
set ylabel 'x1'
set yrange [-1:4]
plot '$out/kkk_x1sq/trajectory.csv' using 1:(column('x[1]')) with lines lw 2 title 'tuning functions', \
     '$out/kkk_ceg/trajectory.csv' using 1:(column('x[1]')) with lines lc rgb '#e51e10' title 'CE, gradient update', \
     '$out/kkk_ce/trajectory.csv' using 1:(column('x[1]')) with lines lc rgb '#0072b2' title 'CE, update Gamma tau_3', \
     '$out/kkk_x1sq/trajectory.csv' using 1:(column('yr')) with lines dashtype 2 title 'y_r'
set ylabel 'theta_hat'
set yrange [-2:12]
set xlabel 't [s]'
plot '$out/kkk_x1sq/trajectory.csv' using 1:(column('theta_hat[1]')) with lines lw 2 title 'tuning functions', \
     '$out/kkk_ceg/trajectory.csv' using 1:(column('theta_hat[1]')) with lines lc rgb '#e51e10' title 'CE, gradient update', \
     '$out/kkk_ce/trajectory.csv' using 1:(column('theta_hat[1]')) with lines lc rgb '#0072b2' title 'CE, update Gamma tau_3', 2 dashtype 2 title 'theta = 2'
unset multiplot
GP
gnuplot "$out/compare.gp"
for ce in kkk_ceg kkk_ce; do python3 -c "import json; print('$ce:', json.load(open('$out/$ce/summary.json'))['message'])"; done
