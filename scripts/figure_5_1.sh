#!/usr/bin/env bash
# Figure 5.1 of the thesis, reproduced: the control u of the Chapter 5 loop
# (n = rho = 3, a0 = 0 known, a1 = 5) with and without a constant 1e-7
# perturbation of eta[1] in the control law, for kappa = 0.5 and kappa = 2.
# RK4 at dt = 1e-5 (kappa = 2 is stiff). Writes runs/figure_5_1/ and
# docs/figures/figure_5_1.png; with a random perturbation (a fresh uniform
# sample in [-1e-7, 1e-7] at every evaluation, a model of rounding noise)
# docs/figures/figure_5_1_random.png. The assertion behind it is the test
# "Figure 5.1: ..." in tests/runtime_loop_test.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."
tfsim=${1:-build/runtime/tfsim}
out=runs/figure_5_1
mkdir -p "$out" docs/figures
for kappa in 0.5 2; do
  for mode in nominal perturbed random; do
    extra=()
    [ "$mode" = perturbed ] && extra=(--perturb 'eta[1]=1e-7')
    [ "$mode" = random ] && extra=(--perturb 'eta[1]=1e-7:random' --seed 1)
    "$tfsim" --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=$kappa \
      --integrator rk4 --dt 1e-5 --sample 1e-3 --t-end 4 --no-plots --quiet \
      --out "$out/kappa_${kappa}_$mode" "${extra[@]}"
  done
done
# |u~ - u| needs both runs on one row: paste them (same 1 ms grid).
for kappa in 0.5 2; do for mode in perturbed random; do
  paste -d, "$out/kappa_${kappa}_$mode/trajectory.csv" "$out/kappa_${kappa}_nominal/trajectory.csv" \
    | awk -F, -v n="$(head -1 "$out/kappa_${kappa}_nominal/trajectory.csv" | awk -F, '{print NF}')" \
      'NR > 1 { d = $4 - $(n + 4); if (d < 0) d = -d; print $1 "," d }' > "$out/deviation_${kappa}_$mode.csv"
done; done
cat > "$out/figure_5_1.gp" <<'GP'
# gnuplot -e "MODE='perturbed'; OUT='figure_5_1.png'; DESC='...'" figure_5_1.gp
set datafile separator ','
set terminal pngcairo size 1200,700 noenhanced
set output OUT
set multiplot layout 2,2 title 'Figure 5.1: u with '.DESC.' in the control law (Chapter 5 plant, a1 = 5)'
set grid
set key top right
set ylabel 'u'
set title 'kappa = c_i = d_i = gamma = 0.5: u'
plot 'kappa_0.5_'.MODE.'/trajectory.csv' using 1:4 with lines lw 2 title 'perturbed', \
     'kappa_0.5_nominal/trajectory.csv' using 1:4 with lines dashtype 2 lc rgb 'black' title 'nominal'
set logscale y
set format y '1e%T'
set ylabel '|u~ - u|'
set title 'kappa = 0.5: |u~ - u|'
plot 'deviation_0.5_'.MODE.'.csv' using 1:2 with lines title '|u~ - u|'
unset logscale y
set format y '%g'
set ylabel 'u'
set xlabel 't [s]'
set title 'kappa = 2: u'
plot 'kappa_2_'.MODE.'/trajectory.csv' using 1:4 with lines lw 2 title 'perturbed', \
     'kappa_2_nominal/trajectory.csv' using 1:4 with lines dashtype 2 lc rgb 'black' title 'nominal'
set logscale y
set format y '1e%T'
set ylabel '|u~ - u|'
set title 'kappa = 2: |u~ - u|'
plot 'deviation_2_'.MODE.'.csv' using 1:2 with lines title '|u~ - u|'
unset multiplot
GP
(cd "$out" && gnuplot -e "MODE='perturbed'; OUT='figure_5_1.png'; DESC='a constant 1e-7 perturbation of eta[1]'" figure_5_1.gp \
           && gnuplot -e "MODE='random'; OUT='figure_5_1_random.png'; DESC='a random (uniform, |e| <= 1e-7) perturbation of eta[1]'" figure_5_1.gp)
cp "$out/figure_5_1.png" "$out/figure_5_1_random.png" docs/figures/
echo "wrote docs/figures/figure_5_1.png and figure_5_1_random.png (data in $out)"
