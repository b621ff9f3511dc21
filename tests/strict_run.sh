#!/usr/bin/env bash
# tfsim strict (issue 15): every examples/strict problem in closed loop with
# the controller of `tfgen strict` (tracking error below 1e-3 after the
# transient, V non-increasing, V(t) - V(0) = -int c|z|^2 along the run, theta_hat
# bounded); the same runs with the design derived independently in GiNaC
# (tests/strict_ref); the textbook example's certainty-equivalence
# controllers escaping in finite time where tuning functions converge; a
# damping problem; determinism; bad options (exit 2, one line, nothing written).
set -u
tfgen=$1; tfsim=$2; ref=$3; src=$4
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
ex=$src/examples/strict
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
# q FILE EXPR: a Python expression over the summary s is true
q() { $py -c "import json,sys; s=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }
# brief FILE: the numbers a failure shows
brief() { $py -c "import json; s=json.load(open('$1')); print(s['status'], s.get('message', ''), s['tracking'], s['lyapunov'], s['theta_hat']['max_abs'])"; }

for e in kkk_x1sq pendulum dc_motor; do
  "$tfgen" strict "$ex/$e.json" --out "$tmp/gen/$e" >/dev/null || bad "tfgen strict $e"
  mkdir -p "$tmp/ref/$e" && "$ref" "$ex/$e.json" "$tmp/ref/$e" || bad "strict_ref $e"
done

# Each example with its true theta, reference and gains (docs/strict-feedback.md, "Closed loop").
declare -A args=(
  [kkk_x1sq]="--theta theta1=2 --reference sin:1,0.5 --t-end 40"
  [pendulum]="--theta gravity=9.81,friction=0.4 --reference sin:1,0.5+sin:0.5,2 --c 2 --gamma 5 --t-end 40"
  [dc_motor]="--theta friction=0.5,load=0.2 --reference step:1,0.5 --t-end 40")
good="s['status'] == 'completed' and s['run']['t_reached'] == s['settings']['t_end'] \
  and s['tracking']['max_abs_e_after_transient'] < 1e-3 and s['lyapunov']['non_increasing'] \
  and s['lyapunov']['identity']['holds'] and s['lyapunov']['identity']['error'] <= s['lyapunov']['identity']['tolerance'] \
  and s['lyapunov']['identity']['error'] < 1e-6 * (1 + s['lyapunov']['V0']) and s['theta_hat']['max_abs'] < 100"
for e in kkk_x1sq pendulum dc_motor; do
  "$tfsim" strict "$ex/$e.json" --controller "$tmp/gen/$e/$e.hpp" ${args[$e]} --out "$tmp/run/$e" >"$tmp/out.txt" \
    && q "$tmp/run/$e/summary.json" "$good" \
    && ok "$e: $(head -1 "$tmp/out.txt")" || bad "$e: $(cat "$tmp/out.txt"; brief "$tmp/run/$e/summary.json")"
  pngs=0; for f in y_yr u z V theta_hat; do [ -s "$tmp/run/$e/$f.png" ] && pngs=$((pngs+1)); done
  [ $pngs = 5 ] && [ -s "$tmp/run/$e/plant/${e}_plant.hpp" ] && ok "$e: five PNGs and the plant header" || bad "$e: $pngs PNGs"
  # The same loop with the independent GiNaC design and its plant: the same run to integrator accuracy.
  "$tfsim" strict "$ex/$e.json" --controller "$tmp/ref/$e/$e.hpp" --plant "$tmp/ref/$e/${e}_plant.hpp" ${args[$e]} \
    --out "$tmp/refrun/$e" --quiet --no-plots \
    && $py - "$tmp/run/$e/summary.json" "$tmp/refrun/$e/summary.json" <<'EOF' && ok "$e: tfgen's controller and strict_ref's agree in closed loop" || bad "$e: tfgen against strict_ref"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert abs(a['lyapunov']['V0'] - b['lyapunov']['V0']) <= 1e-12 * abs(a['lyapunov']['V0']), (a['lyapunov'], b['lyapunov'])
assert abs(a['tracking']['max_abs_e'] - b['tracking']['max_abs_e']) <= 1e-5 * a['tracking']['max_abs_e'], (a['tracking'], b['tracking'])
for k, v in a['theta_hat']['end'].items():
    assert abs(v - b['theta_hat']['end'][k]) <= 1e-5 * (1 + abs(v)), (a['theta_hat'], b['theta_hat'])
EOF
done

# The textbook example (KKK95): certainty equivalence escapes in finite time, tuning functions do not.
"$ref" "$ex/kkk_x1sq.json" "$tmp/ref/kkk_x1sq" --ce --gradient --name kkk_ceg
"$ref" "$ex/kkk_x1sq.json" "$tmp/ref/kkk_x1sq" --ce --name kkk_ce
for ce in kkk_ceg kkk_ce; do
  for b in 1e6 1e100; do
    "$tfsim" strict "$ex/kkk_x1sq.json" --controller "$tmp/ref/kkk_x1sq/$ce.hpp" ${args[kkk_x1sq]} --bound $b \
      --out "$tmp/$ce$b" >"$tmp/$ce$b.txt"
    echo $? >"$tmp/$ce$b.rc"
  done
  [ "$(cat "$tmp/${ce}1e6.rc")" = 1 ] && grep -q "^kkk_x1sq: diverged at t = " "$tmp/${ce}1e6.txt" \
    && q "$tmp/${ce}1e6/summary.json" "s['status'] == 'diverged' and s['run']['t_reached'] < 3 and s['law'].startswith('certainty-equivalence')" \
    && q "$tmp/${ce}1e100/summary.json" "s['status'] == 'diverged' and abs(s['run']['t_reached'] - $($py -c "import json; print(json.load(open('$tmp/${ce}1e6/summary.json'))['run']['t_reached'])")) < 0.02" \
    && [ -s "$tmp/${ce}1e6/trajectory.csv" ] && [ -s "$tmp/${ce}1e6/V.png" ] \
    && ok "$ce: $(head -1 "$tmp/${ce}1e6.txt"); with --bound 1e100 at the same time (a finite escape), exit 1, outputs kept" \
    || bad "$ce: $(cat "$tmp/${ce}1e6.txt" "$tmp/${ce}1e100.txt")"
done
q "$tmp/run/kkk_x1sq/summary.json" "s['status'] == 'completed' and s['law'] == 'tuning-functions'" \
  && ok "kkk_x1sq: tuning functions, same theta, gains, reference and x0: converge" || bad "kkk_x1sq tuning functions"

# Nonlinear damping (spec section 2): kappa in the loop, V(t) - V(0) + int c|z|^2 <= 0.
$py -c "import json; d=json.load(open('$ex/kkk_x1sq.json')); d['name']='kkk_damped'; d['damping']=True; json.dump(d, open('$tmp/kkk_damped.json','w'))"
"$tfgen" strict "$tmp/kkk_damped.json" --out "$tmp/gen/damped" >/dev/null || bad "tfgen strict damped"
"$tfsim" strict "$tmp/kkk_damped.json" --controller "$tmp/gen/damped/kkk_damped.hpp" ${args[kkk_x1sq]} --kappa 0.1 \
  --out "$tmp/run/damped" --quiet --no-plots \
  && q "$tmp/run/damped/summary.json" "$good and s['settings']['kappa'] == [0.1] * 3 and '<=' in s['lyapunov']['identity']['equation']" \
  && ok "kkk_damped, kappa = 0.1: tracks, V non-increasing, V(t) - V(0) + Q <= 0" || bad "damped: $(brief "$tmp/run/damped/summary.json")"

# The identity judged: a plant other than the designed one (f_1 = x1/10 in the true plant, the
# controller designed for f_1 = 0) breaks V(t) - V(0) + Q(t) = 0: exit 1, holds false, outputs kept.
$py -c "import json; d=json.load(open('$ex/kkk_x1sq.json')); d['f'][0]='x1/10'; json.dump(d, open('$tmp/kkk_other.json','w'))"
"$tfgen" strict "$tmp/kkk_other.json" --plant --name kkk_other --out "$tmp/gen/other" >/dev/null || bad "tfgen strict kkk_other"
for integ in auto rosenbrock; do
  "$tfsim" strict "$ex/kkk_x1sq.json" --controller "$tmp/gen/kkk_x1sq/kkk_x1sq.hpp" --plant "$tmp/gen/other/kkk_other_plant.hpp" \
    --theta theta1=2 --t-end 5 --integrator $integ --out "$tmp/other_$integ" --no-plots >"$tmp/out.txt"; rc=$?
  [ $rc = 1 ] && grep -q "identity FAILS: error .* > tolerance" "$tmp/out.txt" && [ -s "$tmp/other_$integ/trajectory.csv" ] \
    && q "$tmp/other_$integ/summary.json" "s['status'] == 'completed' and s['lyapunov']['identity']['holds'] is False \
         and s['lyapunov']['identity']['error'] > 10 * s['lyapunov']['identity']['tolerance']" \
    && ok "$integ, another plant: $(head -1 "$tmp/out.txt"), exit 1" || bad "$integ, another plant: rc $rc $(cat "$tmp/out.txt")"
done
# Bounded on the clock: the other plant over 1e6 s with no step limit (about 1e9 steps, an hour) stops at --max-wall, exit 1.
"$tfsim" strict "$ex/kkk_x1sq.json" --controller "$tmp/gen/kkk_x1sq/kkk_x1sq.hpp" --plant "$tmp/gen/other/kkk_other_plant.hpp" \
  --theta theta1=2 --t-end 1e6 --sample 100 --max-steps 0 --max-wall 2 --out "$tmp/other_wall" --no-plots >"$tmp/out.txt" 2>"$tmp/err.txt"; rc=$?
[ $rc = 1 ] && q "$tmp/other_wall/summary.json" "s['status'] == 'limit' and s['run']['t_reached'] < 1e6" \
  && ok "another plant, --t-end 1e6 --max-steps 0 --max-wall 2: stopped, exit 1: $(head -c 120 "$tmp/err.txt")" \
  || bad "--max-wall: rc $rc $(cat "$tmp/out.txt" "$tmp/err.txt")"
# The designed plant with every integrator: the identity holds to the tolerance derived from its settings.
for integ in adaptive rosenbrock rk4; do
  "$tfsim" strict "$ex/pendulum.json" --controller "$tmp/gen/pendulum/pendulum.hpp" ${args[pendulum]/--t-end 40/--t-end 10} \
    --integrator $integ --out "$tmp/integ_$integ" --no-plots --quiet \
    && q "$tmp/integ_$integ/summary.json" "s['lyapunov']['identity']['holds'] and 0 < s['lyapunov']['identity']['tolerance'] < 1e-3" \
    && ok "pendulum, $integ: identity $($py -c "import json; print(json.load(open('$tmp/integ_$integ/summary.json'))['lyapunov']['identity'])")" \
    || bad "pendulum, $integ: $(brief "$tmp/integ_$integ/summary.json")"
done

# A failure at the first sample (t = 0): one line, exit 1, no crash, the summary written.
while IFS='|' read -r want opts; do
  [ -z "$opts" ] && continue
  "$tfsim" strict "$ex/kkk_x1sq.json" --controller "$tmp/gen/kkk_x1sq/kkk_x1sq.hpp" --theta theta1=2 $opts \
    --out "$tmp/t0" --quiet >"$tmp/so" 2>"$tmp/se"; rc=$?
  [ $rc = 1 ] && [ "$(wc -l <"$tmp/se")" = 1 ] && grep -q "^tfsim strict: kkk_x1sq: diverged at t = 0 s: $want" "$tmp/se" \
    && q "$tmp/t0/summary.json" "s['status'] == 'diverged' and s['run']['t_reached'] == 0 and s['lyapunov']['identity']['holds'] is None" \
    && ok "failure at t = 0 ($opts): $(cat "$tmp/se")" || bad "failure at t = 0 ($opts): rc $rc $(cat "$tmp/se")"
  rm -rf "$tmp/t0"
done <<EOF
.x1. = 2e+06 > 1e+06|--x0 2e6,0,0
.theta1_hat. = 5 > 1|--bound 1 --theta-hat0 5
.x3. = 1e+300 > 1e+06|--x0 0,0,1e300 --integrator rk4
EOF

# Deterministic: the same command twice, the same bytes (but the command line and the wall time).
for k in 1 2; do
  "$tfsim" strict "$ex/kkk_x1sq.json" --controller "$tmp/gen/kkk_x1sq/kkk_x1sq.hpp" --theta theta1=2 --t-end 5 \
    --out "$tmp/det$k" --quiet --no-plots
done
cmp -s "$tmp/det1/trajectory.csv" "$tmp/det2/trajectory.csv" \
  && cmp -s <(grep -v '"command"\|"wall_seconds"\|det[12]' "$tmp/det1/summary.json") <(grep -v '"command"\|"wall_seconds"\|det[12]' "$tmp/det2/summary.json") \
  && ok "two runs: the same trajectory.csv and summary.json" || bad "not deterministic"

# Bad input: one line "tfsim strict: error: ...", exit 2, no OUT.
k=$tmp/gen/kkk_x1sq/kkk_x1sq.hpp p=$tmp/gen/pendulum/pendulum.hpp
$py -c "import json; d=json.load(open('$ex/kkk_x1sq.json')); d['name']='kkk_log'; d['phi'][0]=['log(1 + x1)']; json.dump(d, open('$tmp/kkk_log.json','w'))"
"$tfgen" strict "$tmp/kkk_log.json" --out "$tmp/gen/log" >/dev/null || bad "tfgen strict kkk_log"
l=$tmp/gen/log/kkk_log.hpp
n=0
while IFS='|' read -r want cmd; do
  [ -z "$cmd" ] && continue
  n=$((n+1)); out=$tmp/bad$n
  eval "\"$tfsim\" strict $cmd --out \"$out\"" >"$tmp/so" 2>"$tmp/se"; rc=$?
  if [ $rc = 2 ] && [ ! -e "$out" ] && [ "$(wc -l <"$tmp/se")" = 1 ] && grep -q "^tfsim strict: error: .*$want" "$tmp/se" && [ ! -s "$tmp/so" ]; then
    ok "bad input ($want): $(cat "$tmp/se")"
  else
    bad "bad input '$cmd': rc $rc, $(cat "$tmp/se")"
  fi
done <<EOF
--theta is required|$ex/kkk_x1sq.json --controller $k
give the true value of 'friction'|$ex/pendulum.json --controller $p --theta gravity=9.81
no parameter 'theta2'|$ex/kkk_x1sq.json --controller $k --theta theta1=1,theta2=1
given twice|$ex/kkk_x1sq.json --controller $k --theta theta1=1,theta1=2
--kappa|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --kappa 1
--c: 2 values|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --c 1,2
--c: 0 is not > 0|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --c 0
--gamma: Gamma must be positive definite|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --gamma=-1
--gamma: Gamma must be symmetric|$ex/pendulum.json --controller $p --theta gravity=1,friction=1 --gamma 1,2,3,4
--gamma: 3 values|$ex/pendulum.json --controller $p --theta gravity=1,friction=1 --gamma 1,2,3
--reference|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --reference cos:1,2
--reference 'step:1,0'|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --reference step:1,0
--x0: 2 values|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --x0 1,2
--theta-hat0: 2 values|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --theta-hat0 1,2
states (q, qdot) and theta|$ex/kkk_x1sq.json --controller $p --theta theta1=2
no manifest|$ex/kkk_x1sq.json --controller $tmp/nothere.hpp --theta theta1=2
--rtol|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --integrator rk4 --rtol 1e-6
whole number of RK4 steps|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --integrator rk4 --dt 0.003
--t-end must be > 0|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --t-end 0
--transient|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --transient 30
integrator|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --integrator euler
not a finite number|$ex/kkk_x1sq.json --controller $k --theta theta1=x
cannot read problem file|$tmp/nothere.json --controller $k --theta theta1=2
plant|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --plant $tmp/ref/pendulum/pendulum_plant.hpp
--plant: cannot read header|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --plant $tmp/nothere.hpp
would write about .* above --max-output 2 GB|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --t-end 0.5 --sample 1e-9
--max-output must be >= 0|$ex/kkk_x1sq.json --controller $k --theta theta1=2 --max-output=-1
--x0: phi\\[1\\]\\[1\\]: 'log(1 + x1)' is not defined at x(0) = (-1, 0, 0) (log of 0|$tmp/kkk_log.json --controller $l --theta theta1=2 --x0=-1,0,0
--x0: phi\\[1\\]\\[1\\]: 'log(1 + x1)' is not defined at x(0) = (-2, 0, 0) (log of a negative|$tmp/kkk_log.json --controller $l --theta theta1=2 --x0=-2,0,0
EOF

# An --out that cannot be made (a file in its path): bad input naming --out, nothing written.
touch "$tmp/afile"
"$tfsim" strict "$ex/kkk_x1sq.json" --controller "$k" --theta theta1=2 --out "$tmp/afile/run" >"$tmp/so" 2>"$tmp/se"; rc=$?
[ $rc = 2 ] && [ "$(wc -l <"$tmp/se")" = 1 ] && grep -q "^tfsim strict: error: --out.*afile/run" "$tmp/se" && [ ! -e "$tmp/afile/run" ] \
  && ok "bad --out: $(cat "$tmp/se")" || bad "bad --out: rc $rc $(cat "$tmp/se")"

echo "$fails failure(s)"
[ $fails = 0 ]
