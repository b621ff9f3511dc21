#!/usr/bin/env bash
# tfsim state (issue 13): the Part II closed loops of the thesis's figures,
# the basin Monte Carlo (deterministic, independent of the thread count), the
# plant's certificate column against SymPy, and bad input (exit 2, one line,
# nothing written).
set -u
tfgen=$1; tfsim=$2; src=$3
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
ex=$src/examples/convex
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
# q FILE EXPR: a Python expression over the summary s is true
q() { $py -c "import json,sys; s=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

for e in ex6_4 ex6_5 ex7_3; do "$tfgen" sos "$ex/$e.json" --out "$tmp/$e" >/dev/null || bad "tfgen sos $e"; done
"$tfgen" lmi "$ex/pendulum.json" --objective feasibility --out "$tmp/pendulum" >/dev/null || bad "tfgen lmi pendulum"

# Figure 6.5: Example 6.4 from (5, -5) converges, G > 0 along the run (its slow mode -0.29 +- 1.07i needs 40 s to 1e-3)
"$tfsim" state "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --x0 5,-5 --t-end 40 --out "$tmp/r64" --quiet \
  && q "$tmp/r64/summary.json" "s['runs'][0]['converged'] and s['runs'][0]['min_G'] > 0" \
  && ok "Example 6.4 from (5, -5): converges, min G > 0" || bad "Example 6.4 from (5, -5)"
$py "$src/tests/state_peer.py" "$ex/ex6_4.json" "$tmp/ex6_4/ex6_4.json" "$tmp/r64/run_01/trajectory.csv" >"$tmp/peer.txt" \
  && ok "Example 6.4: u and G of the run against SymPy ($(cat "$tmp/peer.txt"))" || bad "Example 6.4 peer: $(cat "$tmp/peer.txt")"

# Figure 7.1: Example 7.3 from (1, 0) for p = 0.7, 0.9, 1.1, 1.3
"$tfsim" state "$ex/ex7_3.json" --controller "$tmp/ex7_3/ex7_3.hpp" --x0 1,0 --param p=0.7,0.9,1.1,1.3 --t-end 20 \
  --out "$tmp/r73" --quiet \
  && q "$tmp/r73/summary.json" "len(s['runs']) == 4 and all(r['converged'] and r['min_G'] > 0 for r in s['runs']) and [r['p']['p'] for r in s['runs']] == [0.7, 0.9, 1.1, 1.3]" \
  && ok "Example 7.3 from (1, 0), p = 0.7 ... 1.3: all converge" || bad "Example 7.3 p-family"
$py "$src/tests/state_peer.py" "$ex/ex7_3.json" "$tmp/ex7_3/ex7_3.json" "$tmp/r73/run_04/trajectory.csv" p=1.3 >"$tmp/peer.txt" \
  && ok "Example 7.3: u and G against SymPy ($(cat "$tmp/peer.txt"))" || bad "Example 7.3 peer: $(cat "$tmp/peer.txt")"

# Figure 6.6: the rigid body from (w, psi) = (-1, 1, 0, -1, 2, -3)
"$tfsim" state "$ex/ex6_5.json" --controller "$tmp/ex6_5/ex6_5.hpp" --x0=-1,1,0,-1,2,-3 --t-end 60 --out "$tmp/r65" --quiet \
  && q "$tmp/r65/summary.json" "s['runs'][0]['converged'] and s['runs'][0]['min_G'] > 0" \
  && ok "Example 6.5 from (-1, 1, 0, -1, 2, -3): converges" || bad "Example 6.5"

# Figure 6.2: the LMI controller of Example 6.1 on the linearised and on the nonlinear pendulum (sin, cos in f, g)
pend="$ex/pendulum.json --controller $tmp/pendulum/pendulum.hpp --x0 0.1,-2,0.2,-0.4 --t-end 30"
"$tfsim" state $pend --linearised --out "$tmp/pl" --quiet \
  && q "$tmp/pl/summary.json" "s['runs'][0]['converged'] and s['runs'][0]['max_Vdot'] < 0" \
  && ok "pendulum, linearised: converges, dV/dt < 0" || bad "pendulum linearised"
"$tfsim" state $pend --out "$tmp/pn" --quiet \
  && q "$tmp/pn/summary.json" "s['runs'][0]['converged']" && grep -q "std::sin" "$tmp/pn/plant/pendulum_plant.hpp" \
  && ok "pendulum, nonlinear (6.7)-(6.8): the LMI controller stabilises it from (0.1, -2, 0.2, -0.4)" || bad "pendulum nonlinear"
# and loses it from far enough: the initial angles it catches form an interval around 0 inside (-1.5, 1.5)
"$tfsim" state "$ex/pendulum.json" --controller "$tmp/pendulum/pendulum.hpp" --basin x3=-1.5:1.5 --samples 200 --x0 0,0,0,0 \
  --t-end 20 --out "$tmp/pb" --quiet --no-plots \
  && q "$tmp/pb/summary.json" "0 < s['basins'][0]['converged'] < 200" && ok "pendulum: some initial angles in [-1.5, 1.5] are caught, not all" \
  || bad "pendulum basin: $(grep -m3 'converged\|diverged\|slow' "$tmp/pb/summary.json" | tr -d '\n')"

# Examples 6.2, 6.3 without control: x2 = 0, x1 >= 2 does not converge (x1 = 2 stays, x1 > 2 escapes); others do
for e in ex6_2 ex6_3; do
  "$tfsim" state "$ex/$e.json" --x0 "2,0;2.5,0;4,0;1.9,0;3,0.1;-3,3;5,1;0,-4" --t-end 30 --out "$tmp/$e" --quiet \
    && q "$tmp/$e/summary.json" "[r['outcome'] for r in s['runs']] == ['slow', 'diverged', 'diverged'] + ['converged'] * 5 and abs(s['runs'][0]['final_norm'] - 2) < 1e-9" \
    && ok "$e: (2, 0) stays, (2.5, 0) and (4, 0) escape, the others converge" || bad "$e exceptional trajectories"
done
# Example 6.3's equilibria (0, 0), (2, 0) and (3, +-sqrt 3): a stable node, a saddle, two unstable foci
"$tfsim" state "$ex/ex6_3.json" --portrait x1=-1:4,x2=-3:3 --t-end 10 --out "$tmp/p63" --quiet \
  && q "$tmp/p63/summary.json" "[(round(e['x']['x1'], 9), round(e['x']['x2'], 9), e['type']) for e in s['portraits'][0]['equilibria']] == [(0, 0, 'stable'), (2, 0, 'saddle'), (3, round(-3**0.5, 9), 'unstable'), (3, round(3**0.5, 9), 'unstable')]" \
  && ok "Example 6.3: the four equilibria and their types" || bad "Example 6.3 equilibria: $(grep -A3 '"x"' "$tmp/p63/summary.json" | head -20)"

# The basin of Example 6.4 over [-3, 3]^2: every sample converges; the same seed gives the same bytes, on 1 or 2 threads
for t in 1 2; do
  "$tfsim" state "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --basin x1=-3:3,x2=-3:3 --samples 2000 --seed 7 \
    --t-end 40 --threads $t --out "$tmp/b$t" --quiet --no-plots || bad "basin threads $t"
done
q "$tmp/b1/summary.json" "s['basins'][0]['converged'] == 2000 and s['basins'][0]['min_G'] > 0" \
  && ok "Example 6.4 basin: 2000 of 2000 converge, min G > 0" || bad "Example 6.4 basin"
# (the two commands differ in --threads and --out only: their lines are left out of the comparison)
same() { [ -s "$tmp/b1/$1" ] && [ -s "$tmp/b2/$1" ] && cmp -s <(grep -v "$2" "$tmp/b1/$1") <(grep -v "$2" "$tmp/b2/$1") || { echo "differs: $1"; return 1; }; }
same summary.json '"command"' && same report.md '^- command' && same basin_01.csv '^$' && same plant/ex6_4_plant.hpp '^$' \
  && ok "basin: the same seed gives the same summary.json, report.md, basin_01.csv and plant on 1 and 2 threads" || bad "basin not deterministic"
"$tfsim" state "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --basin x1=-3:3,x2=-3:3 --samples 2000 --seed 8 \
  --t-end 40 --out "$tmp/b8" --quiet --no-plots
cmp -s "$tmp/b1/basin_01.csv" "$tmp/b8/basin_01.csv" && bad "basin: another seed gives the same samples" || ok "basin: another seed, other samples"

# Bad input: one line on stderr, exit 2, no output directory
bad_input() {  # NAME PATTERN ARGS...
  local name=$1 pat=$2; shift 2
  rm -rf "$tmp/bad"
  "$tfsim" state "$@" --out "$tmp/bad" >"$tmp/out.txt" 2>"$tmp/err.txt"; local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err.txt")" -eq 1 ] && grep -q "$pat" "$tmp/err.txt" && [ ! -e "$tmp/bad" ]; then
    ok "bad input: $name ($(cat "$tmp/err.txt"))"
  else bad "bad input: $name: rc=$rc $(cat "$tmp/err.txt")"; fi
}
bad_input "controller of another problem" "has states (w1, w2, w3, psi1, psi2, psi3)" "$ex/ex6_4.json" --controller "$tmp/ex6_5/ex6_5.hpp" --x0 1,0
bad_input "malformed range" "is not NAME=LO:HI" "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --portrait x1=-6,x2=-6:6
bad_input "empty range" "is empty" "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --basin x1=3:-3
bad_input "unknown state" "no state 'x3'" "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --basin x3=-1:1
bad_input "wrong x0 size" "3 values for 2 states" "$ex/ex6_4.json" --controller "$tmp/ex6_4/ex6_4.hpp" --x0 1,2,3
bad_input "no controller" "give --controller" "$ex/ex6_4.json" --x0 1,0
bad_input "unknown parameter" "no parameter 'q'" "$ex/ex7_3.json" --controller "$tmp/ex7_3/ex7_3.hpp" --param q=1
# --param outside the box: runs, with a warning that no certificate covers it
"$tfsim" state "$ex/ex7_3.json" --controller "$tmp/ex7_3/ex7_3.hpp" --x0 1,0 --param p=1.5 --out "$tmp/p15" --quiet --no-plots 2>"$tmp/err.txt" \
  && grep -q "p = 1.5 is outside \[0.7, 1.3\]: no certificate covers it" "$tmp/err.txt" \
  && q "$tmp/p15/summary.json" "len(s['warnings']) == 1" && ok "--param outside the box: warning, runs" || bad "--param outside: $(cat "$tmp/err.txt")"

[ $fails -eq 0 ] && echo "all state tests passed" || { echo "$fails state test(s) failed"; exit 1; }
