#!/usr/bin/env bash
# tfsim's command line: bad input (exit 2, one "tfsim: error:" line naming the
# problem), the compile cache, divergence (exit 1, output kept) and the files
# of a normal run.
# Usage: tfsim_cli.sh PATH/TO/tfsim PATH/TO/fake_cxx.sh PATH/TO/tfgen
set -u
tfsim=$1
fake_cxx=$2
tfgen=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
CACHE=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
OUT=$tmp/out
fails=0

pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# check NAME COMMAND...: PASS if the command succeeds, FAIL otherwise.
check() {
  local name=$1; shift
  if "$@"; then pass "$name"; else fail "$name"; fi
}

# The base command of the bad-input cases, as option/value pairs ("" = flag).
base_opts=(--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --t-end 0.1
           --no-plots "" --quiet "" --cache "$CACHE" --out "$OUT/x")

# build_args OVERRIDES...: sets ARGS to the base command with each override
# applied. "--opt VALUE" replaces --opt's value (or adds it), a bare "--flag"
# is added, and "!--opt" drops --opt from the base.
build_args() {
  local -a opts=("${base_opts[@]}")
  local i j name value found
  while [ $# -gt 0 ]; do
    name=$1; shift
    if [ "${name:0:1}" = "!" ]; then
      for ((j = 0; j < ${#opts[@]}; j += 2)); do
        [ "${opts[j]}" = "${name:1}" ] && opts[j]="" && opts[j+1]=""
      done
      continue
    fi
    value=""
    if [ $# -gt 0 ] && [ "${1:0:2}" != "--" ] && [ "${1:0:1}" != "!" ]; then value=$1; shift; fi
    found=0
    for ((j = 0; j < ${#opts[@]}; j += 2)); do
      if [ "${opts[j]}" = "$name" ]; then opts[j+1]=$value; found=1; fi
    done
    [ $found -eq 1 ] || opts+=("$name" "$value")
  done
  ARGS=()
  for ((i = 0; i < ${#opts[@]}; i += 2)); do
    [ -n "${opts[i]}" ] || continue
    ARGS+=("${opts[i]}")
    # A flag has an empty value; an option with a value keeps it.
    case "${opts[i]}" in --no-plots|--quiet|--allow-nonminimum-phase|--trajectory-init) ;; *) ARGS+=("${opts[i+1]}") ;; esac
  done
}

# run_tfsim OVERRIDES...: runs the base command with the overrides; sets RC,
# output in $tmp/stdout and $tmp/stderr.
run_tfsim() {
  build_args "$@"
  "$tfsim" "${ARGS[@]}" >"$tmp/stdout" 2>"$tmp/stderr"
  RC=$?
}

# expect_error NAME KEYWORD OVERRIDES...: exit status 2, exactly one line on
# stderr, starting with "tfsim: error:" and containing KEYWORD (a fixed
# string; empty = any).
expect_error() {
  local name=$1 keyword=$2; shift 2
  rm -rf "$OUT/x"
  run_tfsim "$@"
  local lines why=""
  lines=$(wc -l <"$tmp/stderr")
  [ "$RC" -eq 2 ] || why+=" exit status $RC (expected 2);"
  [ "$lines" -eq 1 ] || why+=" $lines lines on stderr (expected 1);"
  head -n 1 "$tmp/stderr" | grep -q '^tfsim: error:' || why+=" stderr does not start with 'tfsim: error:';"
  [ -z "$keyword" ] || grep -qF -- "$keyword" "$tmp/stderr" || why+=" stderr lacks '$keyword';"
  # Every check runs before anything is generated, compiled or written.
  [ ! -e "$OUT/x" ] || why+=" $OUT/x was written ($(ls "$OUT/x" | tr '\n' ' '));"
  rm -rf "$OUT/x"
  if [ -z "$why" ]; then
    pass "$name -> $(head -n 1 "$tmp/stderr")"
  else
    fail "$name:$why stderr: $(cat "$tmp/stderr")"
  fi
}

# summary_has FILE KEY VALUE: the pretty-printed summary.json has a line
# '"KEY": VALUE' (VALUE as JSON text, e.g. true or "ok").
summary_has() { grep -sqE "^ *\"$2\": $3,?\$" "$1"; }

# is_png FILE: non-empty and starts with the PNG signature 89 50 4E 47 0D 0A 1A 0A.
is_png() {
  [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]
}

# csv_rectangular FILE: every line has as many comma-separated fields as the header.
csv_rectangular() {
  [ -r "$1" ] && awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad || NR < 2 }' "$1"
}

# header_starts_with FILE TEXT: the first line of FILE starts with TEXT.
header_starts_with() { [[ "$(head -n 1 "$1" 2>/dev/null)" == "$2"* ]]; }

# header_contains FILE COLUMNS: the CSV header has COLUMNS (comma-separated), adjacent and in order.
header_contains() {
  local header
  header=$(head -n 1 "$1" 2>/dev/null)
  [[ ",$header," == *",$2,"* ]]
}

# summary_has_key FILE KEY [SECTION]: KEY is a top-level key of summary.json
# (2-space indent), or a key of the top-level object SECTION (4-space indent).
summary_has_key() {
  if [ $# -lt 3 ]; then
    grep -sqE "^  \"$2\": " "$1"
  else
    sed -n "/^  \"$3\": {/,/^  }/p" "$1" 2>/dev/null | grep -qE "^    \"$2\": "
  fi
}

echo "== 1. bad input"
expect_error "K(s) not Hurwitz"        "Hurwitz"                --k 1,-1,1
expect_error "wrong number of k gains" "expected 3"             --k 1,2
expect_error "c = 0"                   "c[1] must be > 0"       --gains c=0
expect_error "d < 0"                   "d[1]"                   --gains d=-1
expect_error "gamma = 0"               "gamma"                  --gains gamma=0
expect_error "kappa < 0"               "kappa"                  --gains kappa=-1
expect_error "Gamma not pos. definite" "positive definite"      --gains 'Gamma[1][2]=5'
expect_error "unknown gain"            "unknown gain"           --gains foo=1
expect_error "b_m = 0"                 "nonzero"                --plant b0=0,a2=1,a1=5
expect_error "missing coefficient"     "missing coefficient a1" --plant b0=1,a2=1
expect_error "malformed number"        "not a finite number"    --plant b0=1,a2=1,a1=abc
expect_error "contradicts --known"     "known"                  --plant b0=1,a2=1,a1=5,a0=2
expect_error "not a coefficient"       "not a coefficient"      --plant b0=1,a2=1,a1=5,z9=1
nmp=(--n 3 --rho 1 --plant b2=1,b1=-1,b0=1,a2=1,a1=1,a0=1 '!--known')
expect_error "non-minimum phase"       "minimum-phase"          "${nmp[@]}"
run_tfsim "${nmp[@]}" --allow-nonminimum-phase
if { [ "$RC" -eq 0 ] || [ "$RC" -eq 1 ]; } && grep -q "warning" "$tmp/stderr"; then
  pass "non-minimum phase with --allow-nonminimum-phase -> exit $RC, $(grep -m1 warning "$tmp/stderr")"
else
  fail "non-minimum phase with --allow-nonminimum-phase: exit status $RC (expected 0 or 1), stderr: $(cat "$tmp/stderr")"
fi
expect_error "unknown --init state"    "no state"               --init 'foo[1]=1'
expect_error "unknown --perturb input" "not an input"           --perturb 'eta[9]=1e-7'
expect_error "bad --integrator"        "auto, adaptive, rosenbrock or rk4"        --integrator euler
expect_error "rho > n"                 ""                       --n 3 --rho 4
expect_error "reference omega < 0"     "--ref-omega"            --ref-omega -1
expect_error "reference omega = 0"     "--ref-omega"            --ref-omega 0
expect_error "reference xi = 0"        "--ref-xi"               --ref-xi 0
expect_error "--bound nan"             "--bound"                --bound nan
expect_error "--bound 0"               "--bound"                --bound 0
expect_error "--tail-from < 0"         "--tail-from"            --tail-from -1
expect_error "--seed < 0"              "--seed"                 --seed -1
expect_error "random perturbation with the adaptive method" "--integrator rk4" --perturb 'eta[1]=1e-7:random'
expect_error "trajectory init with rho_hat(0) = 0" "--trajectory-init" --trajectory-init --init rho_hat=0
run_tfsim '!--out'
if [ "$RC" -eq 2 ]; then pass "missing --out -> $(head -n 1 "$tmp/stderr")"
else fail "missing --out: exit status $RC (expected 2), stderr: $(cat "$tmp/stderr")"; fi

echo "== 2. compile cache"
LOG=$tmp/cxx.log
: >"$LOG"
cache_args=(--cache "$tmp/cache2" --cxx "$fake_cxx" --out "$OUT/cache")
FAKE_CXX_LOG=$LOG run_tfsim "${cache_args[@]}"
check "first run exits 0 (got $RC)" [ "$RC" -eq 0 ]
check "first run calls the compiler once ($(wc -l <"$LOG") line(s) in the log)" [ "$(wc -l <"$LOG")" -eq 1 ]
check "first run: \"cache_hit\": false" summary_has "$OUT/cache/summary.json" cache_hit false
rm -f "$OUT/cache/summary.json"
FAKE_CXX_LOG=$LOG run_tfsim "${cache_args[@]}"
check "second run exits 0 (got $RC)" [ "$RC" -eq 0 ]
check "second run does not call the compiler ($(wc -l <"$LOG") line(s) in the log)" [ "$(wc -l <"$LOG")" -eq 1 ]
check "second run: \"cache_hit\": true" summary_has "$OUT/cache/summary.json" cache_hit true

echo "== 3. divergence"
div=$OUT/div
run_tfsim --gains kappa=2 --integrator rk4 --dt 1e-4 --t-end 1 --out "$div"
check "diverging run exits 1 (got $RC)" [ "$RC" -eq 1 ]
check "stderr has a 'diverged' line naming 't = ' and '--dt'" \
  grep -q 'diverged.*t = .*--dt' "$tmp/stderr"
check "summary.json has \"status\": \"diverged\"" summary_has "$div/summary.json" status '"diverged"'
check "trajectory.csv header starts with t,y,yr,u,x[1]" \
  header_starts_with "$div/trajectory.csv" "t,y,yr,u,x[1]"
check "trajectory.csv keeps the rows before the divergence (>= 2 lines)" \
  [ "$(cat "$div/trajectory.csv" 2>/dev/null | wc -l)" -ge 2 ]
check "summary.json names the signal that left the bound" \
  grep -q '"signal": "[a-z_]*\(\[[0-9]\]\)\?"' "$div/summary.json"
# A user bound: the first signal above it stops the run, named, at its time.
run_tfsim --gains kappa=0.5 --bound 20 --t-end 1 --out "$div/user_bound"
check "a run past --bound 20 exits 1 (got $RC)" [ "$RC" -eq 1 ]
sig=$(sed -n 's/^tfsim: diverged: \([a-z_]*\(\[[0-9]\]\)\?\) |.*| exceeds the bound 20 at t = .*/\1/p' "$tmp/stderr")
check "stderr names the signal, its value, the bound 20 and the time ($(head -c 120 "$tmp/stderr"))" [ -n "$sig" ]
check "summary.json names the same signal ($sig)" grep -qF "\"signal\": \"$sig\"" "$div/user_bound/summary.json"
# Not finite: with no practical bound the RK4 blow-up ends in inf/NaN, which
# is reported as such (never written as a NaN row).
run_tfsim --gains kappa=2 --integrator rk4 --dt 1e-4 --t-end 1 --bound 1e300 --out "$div/nonfinite"
check "a non-finite run exits 1 (got $RC)" [ "$RC" -eq 1 ]
check "stderr says which signal is not finite ($(head -c 200 "$tmp/stderr"))" grep -q 'is not finite at t = ' "$tmp/stderr"
check "trajectory.csv of the non-finite run has no nan or inf" \
  bash -c '! grep -qi "nan\|inf" "$1"' _ "$div/nonfinite/trajectory.csv"

echo "== 3b. a run that cannot go on (issue 14)"
# The n = rho = 4 loop with the default K(s) = (s + 4)^4: a pole near -1e11 1/s at t = 0. The explicit method
# with a small --max-steps stops with the diagnosis (the pole, the step and the sampling period it needs).
stiff=$OUT/stiff
run_tfsim --n 4 --rho 4 !--known --plant b0=2,a3=1,a2=0,a1=-1,a0=0.5 --gains kappa=0.5 --integrator adaptive \
  --max-steps 20000 --t-end 30 --out "$stiff"
check "stopped run exits 1 (got $RC)" [ "$RC" -eq 1 ]
check "stderr: one short line 'cannot go on: stopped by --max-steps after 20000 steps', the pole (-1.0e+11), the advice" \
  bash -c "[ \$(wc -l <'$tmp/stderr') -eq 1 ] && [ \$(wc -c <'$tmp/stderr') -le 240 ] && grep -q 'cannot go on: stopped by --max-steps after 20000 steps at t = .*pole at -1\.0[0-9]e+11.*--integrator rosenbrock' '$tmp/stderr'"
check "summary.json: the diagnosis with the pole and the periods" \
  grep -q '"diagnosis": "stopped by --max-steps after 20000 steps at t = .*pole at -1\.0[0-9]e+11.*explicit method needs h < .*step_rk4 a sampling period below .*--integrator rosenbrock' "$stiff/summary.json"
check "summary.json has \"status\": \"stopped\"" summary_has "$stiff/summary.json" status '"stopped"'
check "summary.json names the fastest pole" grep -q '"abs": 10[0-9]*\.' "$stiff/summary.json"
# --max-wall: the same loop with every other default (auto, K(s) = (s + 4)^4) stops within the limit (1 s
# here), whatever the method, with the diagnosis (the pole) instead of grinding.
t0=$(date +%s)
run_tfsim --n 4 --rho 4 !--known --plant b0=2,a3=1,a2=0,a1=-1,a0=0.5 --gains kappa=0.5 --max-wall 1 --t-end 30 \
  --out "$OUT/stiff_wall"
check "--max-wall 1 stops the run with the diagnosis in a few seconds (rc $RC, $(( $(date +%s) - t0 )) s)" \
  bash -c "[ $RC -eq 1 ] && grep -q 'cannot go on: stopped by --max-wall.*pole at' '$tmp/stderr' && [ $(( $(date +%s) - t0 )) -lt 20 ]"
# With K(s) = (s + 1)^4 the n = rho = 4 loops run (auto: Rosenbrock with the exact Jacobian): the first 5 s with
# V non-increasing and the bounds holding, unstable (b0=2,a3=1,a2=0,a1=-1,a0=0.5) and stable plant (a0 = 0 known).
for p in "b0=2,a3=1,a2=0,a1=-1,a0=0.5|" "b0=1,a3=1,a2=3,a1=2|a0=0"; do
  plant=${p%|*} known=${p#*|}
  kopt=("!--known"); [ -n "$known" ] && kopt=(--known "$known")
  run_tfsim --n 4 --rho 4 "${kopt[@]}" --plant "$plant" --gains kappa=0.5 --k 4,6,4,1 --t-end 5 --out "$OUT/r4"
  check "n = rho = 4, K = (s+1)^4, $plant: 5 s, status ok, V non-increasing, bounds hold (rc $RC)" \
    bash -c "[ $RC -eq 0 ] && grep -q '\"status\": \"ok\"' '$OUT/r4/summary.json' && grep -q '\"V_increased\": false' '$OUT/r4/summary.json' && grep -q '\"violated\": \[\]' '$OUT/r4/summary.json'"
done
# With every default, the --max-wall 1 run above with the default limit: it ends within a minute with the
# diagnosis, instead of grinding. The default limit, from a run that does not give --max-wall, is 60 s (the
# 60 s of that run itself are not spent here: the 1 s run shows the limit stops this loop with the diagnosis).
check "the default --max-wall is 60 s (summary.json of a run without --max-wall)" \
  summary_has "$OUT/r4/summary.json" max_wall '60(\.0)?'
expect_error "--max-steps must be >= 0" "--max-steps and --max-wall must be >= 0" --max-steps -1

echo "== 4. normal run"
norm=$OUT/normal
run_tfsim --t-end 1 '!--quiet' --out "$norm"
check "normal run exits 0 (got $RC)" [ "$RC" -eq 0 ]
expected="t,y,yr,u,x[1],x[2],x[3],eta[1],eta[2],eta[3],lambda[1],lambda[2],lambda[3]"
expected+=",theta_hat[1],theta_hat[2],theta_hat[3],rho_hat,z[1],z[2],z[3],V"
check "trajectory.csv header has the columns $expected" header_contains "$norm/trajectory.csv" "$expected"
check "every trajectory.csv row has as many fields as the header" csv_rectangular "$norm/trajectory.csv"
for key in bounds metrics lyapunov integrator gains plant; do
  check "summary.json has key \"$key\"" summary_has_key "$norm/summary.json" "$key"
done
check "summary.json has key \"V_increased\" (in \"lyapunov\")" summary_has_key "$norm/summary.json" V_increased lyapunov
# tfgen --step --sampling-from: the step file quotes this run's sampling limits (issue 14).
sampling_banner() {
  local rk4 euler
  rk4=$(jq -r '.sampling_limits.step_rk4' "$norm/summary.json")
  euler=$(jq -r '.sampling_limits.step_euler' "$norm/summary.json")
  "$tfgen" --n 3 --rho 3 --known a0=0 --step rk4 --sampling-from "$norm/summary.json" --out "$OUT/step_banner" >/dev/null &&
    grep -qF "step_euler for dt <= $(printf '%.4g' "$euler") s and" "$OUT/step_banner/tf_n3_m0_step.hpp" &&
    grep -qF "with step_rk4 for dt <= $(printf '%.4g' "$rk4") s" "$OUT/step_banner/tf_n3_m0_step.hpp" &&
    grep -qF "plant a0=0,a1=5,a2=1,b0=1; gains c = 0.5,0.5,0.5, d = 0.5,0.5,0.5, gamma = 0.5, k = 12,48,64; t in [0, 1] s." "$OUT/step_banner/tf_n3_m0_step.hpp"
}
check "tfgen --step rk4 --sampling-from the run's summary.json quotes its limits in the banner" sampling_banner
plots=$OUT/plots
run_tfsim '!--no-plots' --out "$plots"
check "run with plots exits 0 (got $RC)" [ "$RC" -eq 0 ]
for png in y_yr.png u.png z.png V.png; do
  check "$png is a non-empty PNG file" is_png "$plots/$png"
done

echo "== 5. honest outputs (issue 10)"
# summary_num FILE SECTION KEY: the number at "KEY" in the top-level object SECTION.
summary_num() { sed -n "/^  \"$2\": {/,/^  }/p" "$1" | sed -n "s/^    \"$3\": \([^,]*\),\?\$/\1/p"; }
# last_t FILE: the t of the last row of a trajectory.csv.
last_t() { tail -n 1 "$1" | cut -d, -f1; }
# 1. The step is the step: --sample must be a whole number of RK4 steps.
expect_error "--sample not a multiple of the RK4 --dt" "whole number of RK4 steps" \
  --integrator rk4 --dt 2e-3 --sample 0.0029
expect_error "--sample 0.0025 with --dt 1e-3" "give --sample 0.003" --integrator rk4 --dt 1e-3 --sample 0.0025
d=$OUT/steps
run_tfsim --integrator rk4 --dt 1e-3 --sample 0.01 --t-end 0.1 --out "$d"
check "rk4 --dt 1e-3 to 0.1 s takes 100 steps ($(summary_num "$d/summary.json" run steps))" \
  [ "$(summary_num "$d/summary.json" run steps)" = 100 ]
check "summary.json records the step used (dt 0.001)" [ "$(summary_num "$d/summary.json" integrator dt)" = 0.001 ]
# 2. --t-end is honoured exactly (the last sample is t_end; RK4 shortens its last step).
for te in 2.5 1.4; do
  run_tfsim --t-end $te --sample 1 --out "$OUT/tend_$te"
  check "--t-end $te --sample 1: t_stop = $te ($(summary_num "$OUT/tend_$te/summary.json" run t_stop))" \
    [ "$(summary_num "$OUT/tend_$te/summary.json" run t_stop)" = $te ]
  check "--t-end $te --sample 1: last row at t = $te ($(last_t "$OUT/tend_$te/trajectory.csv"))" \
    [ "$(last_t "$OUT/tend_$te/trajectory.csv")" = $te ]
done
run_tfsim --t-end 1 --sample 3 --out "$OUT/tend_short" '!--quiet'
check "--t-end 1 --sample 3 simulates to 1 s (rows t = 0 and 1)" \
  [ "$(cut -d, -f1 "$OUT/tend_short/trajectory.csv" | tail -n +2 | tr '\n' ' ')" = "0 1 " ]
check "--t-end 1 --sample 3 prints t = 1 s" grep -q ': ok, t = 1 s' "$tmp/stdout"
d=$OUT/tend_rk4
run_tfsim --integrator rk4 --dt 1e-3 --sample 1 --t-end 1.4005 --out "$d"
check "rk4 to 1.4005 s at dt 1e-3: 1401 steps ($(summary_num "$d/summary.json" run steps))" \
  [ "$(summary_num "$d/summary.json" run steps)" = 1401 ]
check "rk4: the shortened last step is recorded ($(summary_num "$d/summary.json" integrator last_step))" \
  awk -v s="$(summary_num "$d/summary.json" integrator last_step)" 'BEGIN { exit !(s > 0.000499 && s < 0.000501) }'
check "rk4 to 1.4005 s: last row at t = 1.4005" [ "$(last_t "$d/trajectory.csv")" = 1.4005 ]
# 3. A bound above its simulated value is a violation: printed, flagged, exit 1.
d=$OUT/violated
run_tfsim --integrator rk4 --dt 2.9e-3 --sample 0.0029 --t-end 20 --out "$d" '!--quiet'
check "the RK4 run at dt 2.9e-3 diverges (exit $RC)" [ "$RC" -eq 1 ]
check "its summary records dt 0.0029" [ "$(summary_num "$d/summary.json" integrator dt)" = 0.0029 ]
check "its bounds line says VIOLATED ($(grep -m1 bounds "$tmp/stdout"))" grep -q 'bounds:.*> .*VIOLATED' "$tmp/stdout"
check "its summary lists the violated bounds" grep -q '"violated": \[$' "$d/summary.json"
check "theta_tilde_inf has a simulated value" \
  bash -c 'sed -n "/\"theta_tilde_inf\": {/,/}/p" "$1" | grep -q "\"simulated\": "' _ "$d/summary.json"
d=$OUT/loose
run_tfsim --rtol 0.1 --atol 0.1 --t-end 20 --out "$d" '!--quiet'
check "a finished run with a violated bound exits 1 (got $RC)" [ "$RC" -eq 1 ]
check "... its status is \"bound violated\"" summary_has "$d/summary.json" status '"bound violated"'
check "... stderr says bound violated" grep -q '^tfsim: bound violated: ' "$tmp/stderr"
check "a normal run: every bound holds, status ok" \
  bash -c '! grep -q "\"holds\": false" "$1" && grep -q "\"status\": \"ok\"" "$1"' _ "$OUT/normal/summary.json"
run_tfsim --perturb 'eta[1]=1e-7' --t-end 2 --out "$OUT/perturbed"
check "a perturbed law: the bounds are not theorems here (apply false, exit $RC)" \
  bash -c '[ "$1" -eq 0 ] && grep -q "\"apply\": false" "$2"' _ "$RC" "$OUT/perturbed/summary.json"
# 5. One rule for options; headers tfsim cannot simulate are refused.
"$tfgen" --n 4 --rho 2 --design robust --out "$tmp/robust" >/dev/null
"$tfgen" --n 3 --rho 3 --known a0=0 --out "$tmp/ideal" >/dev/null
expect_error "a robust --header" "tfsim building" --header "$tmp/robust/tf_n4_m2.hpp" '!--n' '!--rho' '!--known' \
  --plant b0=1,b1=1,b2=1,a3=1,a2=1,a1=1,a0=1
expect_error "--header with --n" "--header and --n contradict" --header "$tmp/ideal/tf_n3_m0.hpp" '!--rho' '!--known' --n 5
expect_error "--header with --known" "--header and --known" --header "$tmp/ideal/tf_n3_m0.hpp" '!--n' '!--rho' --known a1=7
expect_error "--eps without --report"   "--eps needs --report" --eps 1e-6
expect_error "--sensitivity-input without --report" "--sensitivity-input needs --report" --sensitivity-input y
expect_error "--rtol with rk4"          "--rtol needs an adaptive --integrator" --integrator rk4 --rtol 1e-6
expect_error "--seed without random perturbation" "--seed needs --perturb" --seed 3
expect_error "--rho and --m contradict" "--rho 2 and --m 0" --m 0 --rho 2
run_tfsim --m 0 '!--rho' --out "$OUT/m0"
check "tfsim takes --m as tfgen does (--n 3 --m 0: exit $RC)" [ "$RC" -eq 0 ]
# 6. Found early: nothing generated or written (expect_error checks OUT).
expect_error "random perturbation, adaptive, before generating" "--integrator rk4" --perturb 'eta[1]=1e-7:random'
expect_error "--seed -1 in one short line" "--seed must be an integer >= 0" --seed -1 --perturb 'eta[1]=1e-7:random' --integrator rk4
check "the --seed message has no 300-digit number" [ "$(wc -c <"$tmp/stderr")" -lt 120 ]
expect_error "--trajectory-init with --init yr[0]" "--trajectory-init and --init yr" --trajectory-init --init 'yr[0]=1'
# 7. Progress on a terminal, not in a pipe or with --quiet.
build_args --t-end 2 '!--quiet' --out "$OUT/progress"
TFSIM_PROGRESS_DELAY=0 script -qec "$(printf '%q ' "$tfsim" "${ARGS[@]}")" /dev/null >"$tmp/tty" 2>&1
check "on a terminal a run shows its progress (t, steps, step)" grep -q 't = .* of 2 s, [0-9]* steps, step ' "$tmp/tty"
TFSIM_PROGRESS_DELAY=0 "$tfsim" "${ARGS[@]}" >/dev/null 2>"$tmp/stderr"
check "not on a terminal: no progress line" bash -c '! grep -q " steps, step " "$1"' _ "$tmp/stderr"
build_args --t-end 2 --out "$OUT/progress"
TFSIM_PROGRESS_DELAY=0 script -qec "$(printf '%q ' "$tfsim" "${ARGS[@]}")" /dev/null >"$tmp/tty" 2>&1
check "with --quiet: no progress line on a terminal" bash -c '! grep -q " steps, step " "$1"' _ "$tmp/tty"
TFSIM_PROGRESS_DELAY=0 script -qec "$(printf '%q ' "$tfsim" building --coords absolute --gains 5 --no-plots --no-csv \
  --monte-carlo 4 --out "$OUT/bprogress")" /dev/null >"$tmp/tty" 2>&1
check "tfsim building on a terminal shows the cases done" grep -q 'tfsim building: [0-9]* of [0-9]* cases' "$tmp/tty"

echo "== 6. sensitivity report"
expect_error "unknown --report"        "only report"            --report foo
expect_error "--eps 0"                 "--eps"                  --report sensitivity --eps 0
expect_error "--report with --perturb" "drop --perturb"         --report sensitivity --perturb 'eta[1]=1e-7'
expect_error "bad --sensitivity-input" "not an input"           --report sensitivity --sensitivity-input 'yr[1]'
rep=$OUT/report
run_tfsim '!--no-plots' --report sensitivity --gains kappa=0.5,1 --t-end 0.5 --out "$rep"
check "report run exits 0 (got $RC)" [ "$RC" -eq 0 ]
for f in report.json report.md kappa_0.5/sensitivity.csv kappa_1/fp_error.csv; do
  check "$f exists" [ -s "$rep/$f" ]
done
check "sensitivity.csv header starts with t,u,D[y],D[eta[1]]" \
  header_starts_with "$rep/kappa_0.5/sensitivity.csv" "t,u,D[y],D[eta[1]]"
check "every sensitivity.csv row has as many fields as the header" csv_rectangular "$rep/kappa_1/sensitivity.csv"
for png in kappa_0.5/sensitivity.png kappa_1/fp_error.png max_D_kappa.png fp_error_kappa.png poles_kappa.png; do
  check "$png is a non-empty PNG file" is_png "$rep/$png"
done
check "kappa_1/nu.png is a non-empty PNG file" is_png "$rep/kappa_1/nu.png"
check "sensitivity.csv has the column nu_1_J" header_contains "$rep/kappa_1/sensitivity.csv" nu_1_J
check "report.md has the Table 5.1 comparison" grep -q 'thesis Table 5.1' "$rep/report.md"
# A kappa whose run did not finish gets no verdict, and the report says why
# (RK4 at dt = 2.9e-3 diverges at t = 0.35 s at kappa = 0.5).
rep_div=$OUT/report_diverged
run_tfsim --report sensitivity --gains kappa=0.5 --integrator rk4 --dt 2.9e-3 --sample 0.0029 --t-end 1 --out "$rep_div"
check "a report whose run diverges exits 1 (got $RC)" [ "$RC" -eq 1 ]
check "report.md: kappa = 0.5 did not finish, the signal and the time, no verdict" \
  grep -qE '^- κ = 0\.5: did not finish: u \|.*\| exceeds the bound 1000000 at t = 0\.35[0-9]* s; no verdict\.$' "$rep_div/report.md"
check "report.json: \"verdict\": \"did not finish\", \"safe\": null" \
  bash -c 'grep -q "\"verdict\": \"did not finish\"" "$1" && grep -q "\"safe\": null" "$1"' _ "$rep_div/report.json"
check "report.md has no verdict on the diverged run" \
  bash -c '! grep -qE "in it alone moves u by|; rounding (not )?safe|\| yes \||grows" "$1"' _ "$rep_div/report.md"
# kappa sorted whatever the order of --gains; --no-plots keeps the data against kappa.
rep_ord=$OUT/report_order
run_tfsim --report sensitivity --gains kappa=1,0.5 --t-end 0.5 --out "$rep_ord"
check "report with --gains kappa=1,0.5 exits 0 (got $RC)" [ "$RC" -eq 0 ]
check "report.md: the kappa = 0.5 column first" grep -qF '| x | κ = 0.5 | κ = 1 |' "$rep_ord/report.md"
check "report.md: growth from kappa = 0.5 to kappa = 1" grep -qF -- '- From κ = 0.5 to κ = 1, max Deta[1] grows' "$rep_ord/report.md"
check "--no-plots writes kappa_sweep.csv, kappa ascending" \
  bash -c '[ "$(cut -d, -f1 "$1" | tr "\n" " ")" = "kappa 0.5 1 " ]' _ "$rep_ord/kappa_sweep.csv"
check "--no-plots writes no PNG" bash -c '[ -z "$(find "$1" -name "*.png")" ]' _ "$rep_ord"

# tfsim building: the dispatch to the Section 4.5 sweep (synthetic record).
bld=$OUT/building
"$tfsim" building --coords absolute --gains 10 --no-plots --no-csv --quiet --out "$bld" >"$tmp/stdout" 2>"$tmp/stderr"
RC=$?
check "tfsim building exits 0 (got $RC)" [ "$RC" -eq 0 ]
check "tfsim building writes report.json" [ -s "$bld/report.json" ]
check "tfsim building's report says what --coords both adds" grep -q 'coords both. adds Tables 4.4 and 4.6' "$bld/report.md"
"$tfsim" building --out "$bld" --interval m9=1:2 >"$tmp/stdout" 2>"$tmp/stderr"
RC=$?
check "tfsim building: bad --interval exits 2 (got $RC)" [ "$RC" -eq 2 ]
check "tfsim building: one error line naming the parameter" \
  bash -c '[ "$(wc -l <"$1")" -eq 1 ] && grep -q "^tfsim building: error: --interval: unknown parameter .m9." "$1"' _ "$tmp/stderr"

# building_error NAME KEYWORD ARGS...: `tfsim building --out DIR ARGS` exits 2
# with one "tfsim building: error:" line containing KEYWORD, DIR not created.
building_error() {
  local name=$1 keyword=$2 dir=$OUT/building_bad why=""; shift 2
  rm -rf "$dir"
  "$tfsim" building --out "$dir" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  RC=$?
  [ "$RC" -eq 2 ] || why+=" exit status $RC (expected 2);"
  [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || why+=" $(wc -l <"$tmp/stderr") lines on stderr (expected 1);"
  grep -q '^tfsim building: error:' "$tmp/stderr" || why+=" stderr does not start with 'tfsim building: error:';"
  grep -qF -- "$keyword" "$tmp/stderr" || why+=" stderr lacks '$keyword';"
  [ ! -e "$dir" ] || why+=" $dir was written;"
  if [ -z "$why" ]; then pass "tfsim building $name -> $(head -n 1 "$tmp/stderr")"
  else fail "tfsim building $name:$why stderr: $(cat "$tmp/stderr")"; fi
}
# An option without effect names the option it needs; contradictory options name both.
building_error "--spread without --monte-carlo" "--spread needs --monte-carlo" --spread 0.3
building_error "--interval without --monte-carlo" "--interval needs --monte-carlo" --interval k1=1e7:1.4e7
building_error "--spread with --monte-carlo 0" "--spread needs --monte-carlo" --spread 0.3 --monte-carlo 0
building_error "--seed without --monte-carlo" "--monte-carlo" --seed 3
building_error "--synthetic-seed with --record" "drop --record" --record /nonexistent.AT2 --synthetic-seed 2
building_error "--cache without --header" "--header" --cache "$tmp/c"
building_error "--k and --filter-pole" "--k or --filter-pole" --k 240,21600,864000,1.296e7 --filter-pole 60
# A --header of another design is refused from its manifest, before any compilation.
building_error "an ideal --header" "not a robust n = 4, m = 2 controller" --header "$tmp/ideal/tf_n3_m0.hpp" \
  --cache "$tmp/building_cache"
check "... and nothing was compiled into the cache" [ ! -e "$tmp/building_cache" ]
building_error "--substeps and --h-lambda" "--substeps M or --h-lambda" --substeps 8 --h-lambda 1
building_error "--spread and --interval for all 8 parameters" "--spread or an --interval" --monte-carlo 1 --spread 0.1 \
  --interval m1=5e5:7e5,m2=3e5:4e5,k1=1e7:1.4e7,k2=4e8:5e8,c1=1e6:1.1e6,c2=3e5:4e5,k0=5e4:7e4,alpha=0.3:0.7
"$tfsim" building --coords absolute --gains 10 --monte-carlo 1 --spread 0.1 --interval k1=1e7:1.4e7 \
  --substeps 0 --h-lambda 2 --no-plots --no-csv --quiet --out "$bld/mc" >"$tmp/stdout" 2>"$tmp/stderr"
RC=$?
check "tfsim building with --monte-carlo takes --spread, --interval, --substeps 0 --h-lambda (got $RC)" [ "$RC" -eq 0 ]

echo
if [ $fails -eq 0 ]; then echo "all tfsim CLI checks pass"; else echo "$fails tfsim CLI check(s) failed"; fi
exit $((fails > 0))
