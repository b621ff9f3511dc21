#!/usr/bin/env bash
# The runtimes at their edges: a run that fails at its first sample (every
# runtime: exit 1, or 2 for bad input, one line, no crash), the size a run
# would write refused before it runs (--max-output), --max-wall read on the
# clock (not every N samples), norms from every integration step (not the
# samples), RK4's --sample rule in tfsim state, duplicate runs, a header
# beside another controller's manifest, an --out that cannot be created,
# short stop diagnoses, and the compiler's progress line on a terminal only.
# Usage: runtime_edges.sh TFSIM TFGEN SRC_DIR CACHE_DIR
set -u
tfsim=$1 tfgen=$2 src=$3 cache=$4
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
check() {
  local name=$1; shift
  if "$@"; then pass "$name"; else fail "$name"; fi
}
# q FILE EXPR: the Python expression over the JSON s of FILE holds.
q() { $py -c "import json,sys; s=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

P=(--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --cache "$cache" --no-plots --quiet)
# run CMD...: RC, $tmp/stdout, $tmp/stderr.
run() { timeout 120 "$@" >"$tmp/stdout" 2>"$tmp/stderr"; RC=$?; }
lines() { wc -l <"$tmp/stderr" | tr -d ' '; }
# one_line NAME CODES: the last command exited with one of CODES (e.g. "1 2"), one line on stderr.
one_line() {
  local name=$1 codes=$2 ok=0 c
  for c in $codes; do [ "$RC" -eq "$c" ] && ok=1; done
  check "$name: exit $RC (want $codes), $(lines) stderr line(s): $(head -c 160 "$tmp/stderr")" \
    bash -c "[ $ok -eq 1 ] && [ $(lines) -eq 1 ]"
}

echo "== 1. a run that fails at its first sample (t = 0)"
run "$tfsim" "${P[@]}" --t-end 1 --init 'x[1]=2e6' --out "$tmp/f1"
one_line "tfsim --init x[1]=2e6 (beyond --bound)" 1
check "  it says diverged at t = 0" grep -q 'diverged: x\[1\] .* at t = 0 s' "$tmp/stderr"
check "  summary.json: status diverged at t = 0" q "$tmp/f1/summary.json" "s['status'] == 'diverged' and s['divergence']['t'] == 0"
run "$tfsim" "${P[@]}" --t-end 1 --perturb 'eta[1]=0.01' --out "$tmp/f2"
one_line "tfsim --perturb eta[1]=0.01" "0 1"
run "$tfsim" "${P[@]}" --t-end 1 --bound 1 --init rho_hat=5 --out "$tmp/f3"
one_line "tfsim --bound 1 --init rho_hat=5" 1
run "$tfsim" --n 3 --rho 3 --known a0=0 --plant b0=1e308,a2=1,a1=5 --cache "$cache" --no-plots --quiet --t-end 1 \
  --out "$tmp/f4"
one_line "tfsim --plant b0=1e308,..." "1 2"
run "$tfsim" "${P[@]}" --t-end 1 --init 'x[1]=2e6' --report sensitivity --out "$tmp/f5"
one_line "tfsim --report sensitivity --init x[1]=2e6" 1
run "$tfsim" "${P[@]}" --t-end 1 --bound 1 --init rho_hat=5 --report sensitivity --out "$tmp/f6"
one_line "tfsim --report sensitivity --bound 1 --init rho_hat=5" 1
# tfsim state: an initial state beyond --bound is refused (the run would stop at t = 0).
ex=$src/examples/convex
run "$tfsim" state "$ex/ex6_2.json" --x0 5,0 --bound 1 --t-end 1 --no-plots --quiet --cache "$cache" --out "$tmp/s1"
one_line "tfsim state --x0 5,0 --bound 1" 2
check "  it names --x0 and --bound" grep -q -- '--x0 5,0: .*--bound' "$tmp/stderr"
check "  nothing written" test ! -e "$tmp/s1"
# tfsim building: a record of 1e306 g integrates to a velocity beyond double: refused by the reader, one line.
at2=$tmp/huge.AT2
printf 'PEER\nhuge first sample\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=   4, DT=   .0100 SEC\n1e306 0 0 0\n' >"$at2"
run "$tfsim" building --record "$at2" --gains 5 --coords relative --no-plots --quiet --out "$tmp/b0"
one_line "tfsim building, a record of 1e306 g" 2
check "  it names the file, the line and the sample" grep -q 'huge.AT2:5: .*overflows at sample 2' "$tmp/stderr"
check "  nothing written" test ! -e "$tmp/b0"
# A record of 1e300 g is read, and the building's state leaves double at the first step.
printf 'PEER\nhuge first sample\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=   4, DT=   .0100 SEC\n1e300 0 0 0\n' >"$at2"
run "$tfsim" building --record "$at2" --gains 5 --coords relative --no-plots --quiet --out "$tmp/b1"
check "tfsim building, a record of 1e300 g: exit $RC (want 1), no crash: $(head -c 160 "$tmp/stderr")" \
  bash -c "[ $RC -eq 1 ]"
check "  one line per case (uncontrolled, G = 5), each failing within the first sample" \
  bash -c "[ $(lines) -eq 2 ] && [ \$(grep -c '^tfsim building: relative coordinates, .*: non-finite state or control at t = [0-9.e-]* s$' '$tmp/stderr') -eq 2 ]"

echo "== 2. the size a run would write, refused before it runs"
run "$tfsim" "${P[@]}" --t-end 0.5 --sample 1e-9 --out "$tmp/big"
one_line "tfsim --t-end 0.5 --sample 1e-9" 2
check "  the estimate and --max-output in the message" grep -q 'would write about .* GB .*above --max-output 2 GB' "$tmp/stderr"
check "  nothing written" test ! -e "$tmp/big"
run "$tfsim" "${P[@]}" --t-end 1 --max-output 10k --out "$tmp/big2"
one_line "tfsim --max-output 10k (a 1 s run of 100 samples)" 2
run "$tfsim" "${P[@]}" --t-end 1 --max-output lots --out "$tmp/big3"
one_line "tfsim --max-output lots" 2
check "  it names --max-output" grep -q -- '--max-output' "$tmp/stderr"
run "$tfsim" state "$ex/ex6_2.json" --x0 1,0 --t-end 1000 --sample 1e-6 --no-plots --quiet --cache "$cache" --out "$tmp/s2"
one_line "tfsim state --t-end 1000 --sample 1e-6" 2
check "  nothing written" test ! -e "$tmp/s2"

echo "== 3. --max-wall on the clock"
# One sample after 100 s of RK4 steps of 1e-7 (1e9 steps): the limit must stop it between samples.
t0=$(date +%s.%N)
run "$tfsim" "${P[@]}" --integrator rk4 --dt 1e-7 --sample 100 --t-end 100 --max-steps 0 --max-wall 1 --out "$tmp/w"
dt=$($py -c "import time; print(round(time.time() - $t0, 1))")
one_line "tfsim --max-wall 1 with 1e9 steps between two samples ($dt s)" 1
check "  stopped by --max-wall within a few seconds ($dt s)" \
  bash -c "grep -q 'stopped by --max-wall' '$tmp/stderr' && $py -c 'import sys; sys.exit(0 if $dt < 8 else 1)'"
check "  the stop line is short ($(head -1 "$tmp/stderr" | wc -c) characters; the diagnosis in summary.json)" \
  bash -c "[ $(head -1 "$tmp/stderr" | wc -c) -le 240 ] && grep -q '\"diagnosis\"' '$tmp/w/summary.json'"

t0=$(date +%s.%N)
run "$tfsim" state "$ex/ex6_2.json" --x0 1,0 --integrator rk4 --dt 1e-6 --sample 1000 --t-end 1000 --max-wall 0.5 \
  --no-plots --quiet --out "$tmp/sw"
dt=$($py -c "import time; print(round(time.time() - $t0, 1))")
one_line "tfsim state --max-wall 0.5 with 1e9 RK4 steps between two samples ($dt s)" 1
check "  within a few seconds ($dt s)" $py -c "import sys; sys.exit(0 if $dt < 8 else 1)"
check "  summary.json: the run stopped by max_wall" q "$tmp/sw/summary.json" "s['runs'][0]['stopped_by'] == 'max_wall'"

echo "== 4. norms and bounds from every integration step"
run "$tfsim" "${P[@]}" --t-end 20 --out "$tmp/n1"
rc1=$RC
run "$tfsim" "${P[@]}" --t-end 20 --sample 1 --out "$tmp/n2"
check "both runs finish (rc $rc1, $RC)" bash -c "[ $rc1 -eq 0 ] && [ $RC -eq 0 ]"
for k in u_inf e_inf z_inf theta_tilde_inf u_l2 e_l2 z_l2 u_rms e_rms; do
  check "metrics.$k with --sample 1 equals the default sample's (rel. 1e-6)" \
    $py -c "
import json, sys
a = json.load(open('$tmp/n1/summary.json'))['metrics']['$k']; b = json.load(open('$tmp/n2/summary.json'))['metrics']['$k']
print('   ', '$k', a, b); sys.exit(0 if abs(a - b) <= 1e-6 * max(abs(a), 1e-12) else 1)"
done
check "||u||_inf with --sample 1 is the peak over the steps (above 28), not the samples' 7.76" \
  q "$tmp/n2/summary.json" "s['metrics']['u_inf'] > 28"
check "the (2.126) check uses the norms over every step" \
  q "$tmp/n2/summary.json" "s['bounds']['z_inf_2126']['phi_inf'] > 0 and abs(s['bounds']['z_inf_2126']['value'] - json.load(open('$tmp/n1/summary.json'))['bounds']['z_inf_2126']['value']) <= 1e-6 * s['bounds']['z_inf_2126']['value']"
"$tfgen" lmi "$ex/pendulum.json" --out "$tmp/pend" >/dev/null 2>&1 || fail "tfgen lmi pendulum"
pend=("$ex/pendulum.json" --controller "$tmp/pend/pendulum.hpp" --x0 0.1,-2,0.2,-0.4 --t-end 10 --cache "$cache" --no-plots --quiet)
run "$tfsim" state "${pend[@]}" --out "$tmp/p1"; rc1=$RC
run "$tfsim" state "${pend[@]}" --sample 1 --out "$tmp/p2"
check "tfsim state: max |u| and max dV/dt with --sample 1 equal the default's (rc $rc1, $RC)" \
  $py -c "
import json, sys
a = json.load(open('$tmp/p1/summary.json'))['runs'][0]; b = json.load(open('$tmp/p2/summary.json'))['runs'][0]
print('   ', a['max_abs_u'], b['max_abs_u'], a['max_Vdot'], b['max_Vdot'])
sys.exit(0 if abs(a['max_abs_u'] - b['max_abs_u']) <= 1e-6 * abs(a['max_abs_u']) and abs(a['max_Vdot'] - b['max_Vdot']) <= 1e-6 * abs(a['max_Vdot']) + 1e-12 else 1)"

echo "== 5. RK4's --sample rule in tfsim state"
run "$tfsim" state "$ex/ex6_2.json" --x0 1,0 --integrator rk4 --dt 1e-3 --sample 0.0015 --quiet --out "$tmp/r"
one_line "tfsim state --integrator rk4 --dt 1e-3 --sample 0.0015" 2
check "  it names --sample and --dt" grep -q -- '--sample 0.0015 is not a whole number of RK4 steps of --dt 0.001' "$tmp/stderr"

echo "== 6. a run given twice"
run "$tfsim" "${P[@]}" --t-end 1 --gains kappa=0.5,0.5 --out "$tmp/g"
one_line "tfsim --gains kappa=0.5,0.5" 2
check "  it names --gains and the folder" grep -q -- '--gains: kappa 0.5 given twice .*kappa_0.5' "$tmp/stderr"
run "$tfsim" "${P[@]}" --t-end 1 --gains kappa=0.5,c=1,c=2 --out "$tmp/g2"
one_line "tfsim --gains kappa=0.5,c=1,c=2" 2
run "$tfsim" "${P[@]}" --plant b0=1,a2=1,a1=5 --t-end 1 --out "$tmp/g3"
one_line "tfsim --plant P --plant P" 2
check "  it names --plant" grep -q -- '--plant .*the same plant' "$tmp/stderr"

echo "== 7. a header beside another controller's manifest"
h=$tmp/hdr; mkdir -p "$h"
cp "$src/generated/tf_n3_m0_a0.hpp" "$src/generated/tf_n3_m0_a0.json" "$h/"
sed -i 's/(ideal design)/(robust design)/' "$h/tf_n3_m0_a0.hpp"
run "$tfsim" --header "$h/tf_n3_m0_a0.hpp" --plant b0=1,a2=1,a1=5 --cache "$cache" --no-plots --quiet --t-end 1 --out "$tmp/h1"
one_line "tfsim --header (robust) beside an ideal manifest" 2
check "  it names the header, the manifest and the design" grep -q -- '--header .*does not match its manifest .*the design is robust in the header, ideal in the manifest' "$tmp/stderr"
cp "$src/generated/tf_n3_m0_a0.hpp" "$h/"
$py -c "
import json; m = json.load(open('$h/tf_n3_m0_a0.json')); m['par'][0] = 'sigma'; json.dump(m, open('$h/tf_n3_m0_a0.json', 'w'))"
run "$tfsim" --header "$h/tf_n3_m0_a0.hpp" --plant b0=1,a2=1,a1=5 --cache "$cache" --no-plots --quiet --t-end 1 --out "$tmp/h2"
one_line "tfsim --header with a manifest of other slots" 2
check "  it names the slot" grep -q 'par slot 1 is k\[1\] in the header, sigma in the manifest' "$tmp/stderr"
run "$tfsim" building --header "$h/tf_n3_m0_a0.hpp" --gains 5 --no-plots --quiet --out "$tmp/h3"
one_line "tfsim building --header with a mismatched manifest" 2

echo "== 8. an --out that cannot be created"
: >"$tmp/file"
run "$tfsim" "${P[@]}" --t-end 1 --out "$tmp/file/run"
one_line "tfsim --out under a file" 2
check "  it names --out, no library text" bash -c "grep -q -- '--out .*file/run: cannot create the directory' '$tmp/stderr' && ! grep -q 'filesystem error' '$tmp/stderr'"
run "$tfsim" state "$ex/ex6_2.json" --x0 1,0 --t-end 1 --quiet --out "$tmp/file/run"
one_line "tfsim state --out under a file" 2
run "$tfsim" building --gains 5 --coords relative --no-plots --no-csv --quiet --out "$tmp/file/run"
one_line "tfsim building --out under a file" 2

echo "== 9. the compiler's progress line: on a terminal only"
pc=$tmp/pcache
one=(--n 1 --rho 1 --plant b0=1,a0=-1 --no-plots --t-end 0.1)
TFSIM_PROGRESS_DELAY=0 timeout 300 "$tfsim" "${one[@]}" --cache "$pc" --out "$tmp/c1" 2>"$tmp/stderr" >/dev/null
check "not a terminal: nothing on stderr while it compiles (rc $?)" test ! -s "$tmp/stderr"
rm -rf "$pc"
TFSIM_PROGRESS_DELAY=0 timeout 300 script -qec "'$tfsim' ${one[*]} --cache '$pc' --out '$tmp/c2'" /dev/null >"$tmp/tty" 2>&1
check "on a terminal: 'compiling tf_n1_m0: ... header, ..., N s so far'" grep -q 'compiling tf_n1_m0: .* header, .* s so far' "$tmp/tty"
rm -rf "$pc"
TFSIM_PROGRESS_DELAY=0 timeout 300 script -qec "'$tfsim' state '$ex/ex6_2.json' --x0 1,0 --t-end 0.1 --no-plots --cache '$pc' --out '$tmp/c3'" /dev/null >"$tmp/tty" 2>&1
check "tfsim state on a terminal: 'compiling NAME: ... header, ..., N s so far'" grep -q 'compiling [a-z0-9_]*: .* header, .* s so far' "$tmp/tty"
rm -rf "$pc"
"$tfgen" strict "$src/examples/strict/kkk_x1sq.json" --out "$tmp/kkk" >/dev/null
TFSIM_PROGRESS_DELAY=0 timeout 300 script -qec "'$tfsim' strict '$src/examples/strict/kkk_x1sq.json' --controller '$tmp/kkk/kkk_x1sq.hpp' --theta theta1=2 --reference sin:1,0.5 --t-end 0.1 --no-plots --cache '$pc' --out '$tmp/c4'" /dev/null >"$tmp/tty" 2>&1
check "tfsim strict on a terminal: 'compiling kkk_x1sq: ... header, ..., N s so far'" grep -q 'compiling kkk_x1sq: .* header, .* s so far' "$tmp/tty"

echo
if [ "$fails" -eq 0 ]; then echo "all runtime edge checks passed"; else echo "$fails runtime edge check(s) FAILED"; fi
[ "$fails" -eq 0 ]
