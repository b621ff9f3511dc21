#!/usr/bin/env bash
# The figures of docs/roa.md "Examples": for each example `tfgen roa`
# certifies {V < gamma}, `tfsim state --basin --roa` samples the basin against
# it, and the basin map is drawn with the boundary {V = gamma} of every
# certificate and, where it is known, the true boundary of the region of
# attraction: for Van der Pol in reversed time the limit cycle (the stable
# limit cycle of the forward-time Van der Pol, simulated here with RK4), for
# the x1x2 system the hyperbola x1 x2 = 1 (for x1x2_box at p = 2 too).
# Writes runs/roa_report/ and docs/figures/roa_*.png.
# Usage: scripts/roa_report.sh [tfgen] [tfsim]
set -euo pipefail
cd "$(dirname "$0")/.."
tfgen=${1:-build/codegen/tfgen}; tfsim=${2:-build/runtime/tfsim}
out=runs/roa_report; ex=examples/roa
rm -rf "$out"; mkdir -p "$out" docs/figures
B2=(--basin x1=-3:3,x2=-3:3 --samples 4000 --seed 1 --bound 100)

# cert TAG PROBLEM ARGS...: tfgen roa into $out/TAG (its printed lines in $out/TAG.txt)
cert() { local tag=$1 pb=$2; shift 2; "$tfgen" roa "$pb" "$@" --out "$out/$tag" >"$out/$tag.txt"; }
# basin TAG PROBLEM CERT ARGS...: tfsim state --basin --roa into $out/TAG.state
basin() { local tag=$1 pb=$2 c=$3; shift 3; "$tfsim" state "$pb" "$@" --roa "$c" --out "$out/$tag.state" --quiet; }

cert vdp2 $ex/vdp.json; cert vdp4 $ex/vdp.json --degree 4; cert vdp6 $ex/vdp.json --degree 6
for d in 2 4 6; do basin vdp$d.b $ex/vdp.json "$out/vdp$d/vdp.roa.json" "${B2[@]}" --t-end 25 --no-plots; done
cert x1x2 $ex/x1x2.json; cert x1x2_V $ex/x1x2.json --V "x1^2 + x2^2" --d 2; cert x1x2_4 $ex/x1x2.json --degree 4
for t in x1x2 x1x2_V x1x2_4; do basin $t.b $ex/x1x2.json "$out/$t/x1x2.roa.json" "${B2[@]}" --t-end 20 --no-plots; done
cert box $ex/x1x2_box.json --V "x1^2 + x2^2"
basin box $ex/x1x2_box.json "$out/box/x1x2_box.roa.json" "${B2[@]}" --t-end 20
cert three $ex/three_state.json
basin three $ex/three_state.json "$out/three/three_state.roa.json" --basin x1=-3:3,x2=-3:3 --x0 0,0,0 \
  --samples 4000 --seed 1 --bound 100 --t-end 40
"$tfgen" lmi examples/convex/pendulum.json --decay 1 --out "$out/lmi" >"$out/lmi.txt"
cert pendulum examples/convex/pendulum_poly.json --controller "$out/lmi/pendulum.hpp"
basin pendulum examples/convex/pendulum_poly.json "$out/pendulum/pendulum_poly.roa.json" \
  --controller "$out/lmi/pendulum.hpp" --basin x3=-0.2:0.2,x4=-0.5:0.5 --x0 0,0,0,0 --samples 4000 --seed 1 \
  --bound 100 --t-end 20

# The true boundaries: Van der Pol's limit cycle and the hyperbola x1 x2 = 1.
/usr/bin/python3 - "$out" <<'PY'
import sys
out = sys.argv[1]
f = lambda x, y: (y, -x + (1 - x * x) * y)  # forward-time Van der Pol: its limit cycle is stable
x, y, h = 2.0, 0.0, 1e-3
def step(x, y):
    k1 = f(x, y); k2 = f(x + h / 2 * k1[0], y + h / 2 * k1[1])
    k3 = f(x + h / 2 * k2[0], y + h / 2 * k2[1]); k4 = f(x + h * k3[0], y + h * k3[1])
    return x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]), y + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
for _ in range(40000): x, y = step(x, y)   # onto the cycle
with open(f"{out}/limit_cycle.csv", "w") as o:
    o.write("x1,x2\n")
    for _ in range(6700): x, y = step(x, y); o.write(f"{x},{y}\n")  # one period (6.663) and a little
with open(f"{out}/hyperbola.csv", "w") as o:  # x1 x2 = 1; for x1x2_box at p = 2, p x1 x2 = 2 is the same curve
    o.write("x1,x2\n")
    for s in (1, -1):
        for k in range(301):
            a = 1 / 3 + k * (3 - 1 / 3) / 300
            o.write(f"{s * a},{s / a}\n")
        o.write("\n")
PY

# fig PNG TITLE BASIN_CSV TRUE_CSV TRUE_TITLE CURVES...: a basin map with certified curves (CSV:TITLE)
fig() {
  local png=$1 title=$2 basin=$3 truth=$4 ttitle=$5; shift 5
  local plot="plot '$basin' using 3:(\$2==0?\$4:1/0) with points pt 7 ps 0.3 lc rgb '#b0d8b0' title 'converged', \
'' using 3:(\$2!=0?\$4:1/0) with points pt 2 ps 0.5 lc rgb '#d00000' title 'diverged or slow'"
  local colours=('#0072b2' '#e69f00' '#9400d3') k=0 c
  for c in "$@"; do
    plot+=", '${c%%|*}' using 1:2 with lines lw 3 lc rgb '${colours[$k]}' title '${c#*|}'"; k=$((k+1))
  done
  [ -n "$truth" ] && plot+=", '$truth' using 1:2 with lines lw 2 dt 2 lc rgb 'black' title '$ttitle'"
  gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 800,700 noenhanced
set output 'docs/figures/$png'
set key autotitle columnhead
set key below
set grid
set title "$title"
set xlabel 'x1'; set ylabel 'x2'
set xrange [-3:3]; set yrange [-3:3]
$plot
GP
}
g() { grep -m1 -o 'gamma = [0-9/]*' "$out/$1.txt" | cut -d' ' -f3; }
fig roa_vdp.png "Van der Pol in reversed time: certified sets over 4000 samples" "$out/vdp6.b.state/basin_01.csv" \
  "$out/limit_cycle.csv" "limit cycle (the true boundary)" \
  "$out/vdp2.b.state/roa_basin_01.csv|quadratic V < $(g vdp2)" "$out/vdp4.b.state/roa_basin_01.csv|quartic V < $(g vdp4)" \
  "$out/vdp6.b.state/roa_basin_01.csv|sextic V < $(g vdp6)"
fig roa_x1x2.png "x1' = -x1 + 2 x1^2 x2, x2' = -x2: certified sets over 4000 samples" "$out/x1x2_4.b.state/basin_01.csv" \
  "$out/hyperbola.csv" "x1 x2 = 1 (the true boundary)" \
  "$out/x1x2.b.state/roa_basin_01.csv|default V < $(g x1x2)" "$out/x1x2_V.b.state/roa_basin_01.csv|x1^2 + x2^2 < $(g x1x2_V)" \
  "$out/x1x2_4.b.state/roa_basin_01.csv|quartic V < $(g x1x2_4)"
fig roa_x1x2_box.png "x1x2_box at p = 2 (the worst case of the box): x1^2 + x2^2 < $(g box)" "$out/box.state/basin_03.csv" \
  "$out/hyperbola.csv" "p x1 x2 = 2 at p = 2" "$out/box.state/roa_basin_03.csv|certified for every p in [1, 2]"
cp "$out/three.state/basin_01.png" docs/figures/roa_three_state.png
cp "$out/pendulum.state/basin_01.png" docs/figures/roa_pendulum.png
for t in vdp2 vdp4 vdp6 x1x2 x1x2_V x1x2_4 box three pendulum; do
  grep -m1 '^certified' "$out/$t.txt" | sed "s/^/$t: /"; grep -m1 '^area\|^semi' "$out/$t.txt" || true
done
for s in "$out"/*.state; do
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['roa']
for b in r['basins']: print(sys.argv[2], b['p'], 'inside', b['inside'], 'converged', b['inside_converged'], 'of', b['samples'], 'coverage', b['coverage'])" "$s/summary.json" "$(basename "$s")"
done
