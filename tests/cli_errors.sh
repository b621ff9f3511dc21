#!/usr/bin/env bash
# Bad input: exit code 2, exactly one line on stderr naming the problem, and
# no file written.
set -u
tfgen=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
expect_error() {  # expect_error "pattern" args...
  local pattern=$1; shift
  local out="$tmp/out"; rm -rf "$out"
  "$tfgen" "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$? lines
  lines=$(wc -l <"$tmp/stderr")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qiE -- "$pattern" "$tmp/stderr" \
     || [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
    echo "FAIL: tfgen $* -> rc=$rc, stderr: $(cat "$tmp/stderr")"; fails=$((fails+1))
  else
    echo "ok: tfgen $* -> $(cat "$tmp/stderr")"
  fi
}
expect_error "rho 4 exceeds --n 3" --n 3 --rho 4
expect_error "rho must be at least 1" --n 3 --rho 0
expect_error "n must be at least 1" --n 0 --rho 1
expect_error "'a5' is not a coefficient" --n 3 --rho 3 --known a5=1
expect_error "'b0' is b_m" --n 3 --rho 3 --known b0=1
expect_error "malformed number" --n 3 --rho 3 --known a0=1.2.3
expect_error "not NAME=VALUE" --n 3 --rho 3 --known a0
expect_error "given twice" --n 3 --rho 3 --known a0=1,a0=2
expect_error "largest supported order" --n 11 --rho 1
expect_error "largest supported relative degree" --n 7 --rho 7
expect_error "not expected|unknown|--frobnicate" --n 3 --rho 3 --frobnicate
expect_error "could not be converted|invalid|--n" --n three --rho 3
expect_error "not 'ideal' or 'robust'" --n 3 --rho 3 --design fancy
expect_error "not a C identifier" --n 3 --rho 3 --name 3abc
expect_error "contradicts" --n 3 --rho 2 --m 0
expect_error "not an input of the control law" --n 3 --rho 3 --sensitivity zeta1
expect_error "expected 3" --n 3 --rho 3 --sensitivity eta1 --k 1,2
expect_error "malformed number" --n 3 --rho 3 --sensitivity eta1 --k 1,x,2
expect_error "not 'text' or 'json'" --n 3 --rho 3 --sensitivity eta1 --format xml
expect_error "not 'cpp', 'c' or 'mex'" --n 3 --rho 3 --lang fortran
expect_error "not 'double' or 'float'" --n 3 --rho 3 --scalar half
expect_error "not 'euler' or 'rk4'" --n 3 --rho 3 --step midpoint
# --sampling-from (issue 14): the summary.json of a tfsim run of this controller.
printf '{"controller": {"n": 3, "rho": 3}, "plant": {"known": {"a0": 0}, "theta": {"b0": 1}}, "status": "stopped", "sampling_limits": null}\n' >"$tmp/stopped.json"
printf '{"controller": {"n": 2, "rho": 1}, "plant": {"known": {}}, "sampling_limits": {"step_euler": 1e-3, "step_rk4": 1e-3}}\n' >"$tmp/n2.json"
printf '{"controller": {"n": 3, "rho": 3}, "plant": {"known": {"a0": 0}}, "sampling_limits": {"step_euler": "x"}}\n' >"$tmp/wrong_type.json"
printf '{"n": 3' >"$tmp/broken.json"
expect_error "--sampling-from needs --step" --n 3 --rho 3 --known a0=0 --sampling-from "$tmp/stopped.json"
expect_error "--sampling-from .*stopped.json: the run has no sampling limits \(status 'stopped'" --n 3 --rho 3 --known a0=0 --step rk4 --sampling-from "$tmp/stopped.json"
expect_error "--sampling-from .*stopped.json: the run's controller has other known coefficients" --n 3 --rho 3 --step rk4 --sampling-from "$tmp/stopped.json"
expect_error "--sampling-from .*n2.json: the run's controller has n = 2, rho = 1, not n = 3, rho = 3" --n 3 --rho 3 --step rk4 --sampling-from "$tmp/n2.json"
expect_error "--sampling-from .*wrong_type.json: not a tfsim summary.json \(a field" --n 3 --rho 3 --known a0=0 --step rk4 --sampling-from "$tmp/wrong_type.json"
expect_error "--sampling-from .*broken.json: not a JSON file" --n 3 --rho 3 --step rk4 --sampling-from "$tmp/broken.json"
expect_error "--sampling-from .*missing.json: cannot read the file" --n 3 --rho 3 --step rk4 --sampling-from "$tmp/missing.json"
expect_error "--sampling-from applies to the controller, not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --sampling-from "$tmp/stopped.json"
expect_error "not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --lang c
# The robust design has the C variant (issue 16: --lang mex wraps it), not float.
expect_error "--scalar float is not available for --design robust" --n 4 --rho 2 --design robust --scalar float
expect_error "--scalar float is not available for --design robust" --n 4 --rho 2 --design robust --lang c --scalar float
# --lang mex (docs/matlab.md) is the C variant in double: float contradicts it.
expect_error "--lang mex and --scalar float contradict" --n 3 --rho 3 --lang mex --scalar float
expect_error "--lang mex and --scalar float contradict" --n 4 --rho 2 --design robust --lang mex --scalar float
expect_error "--lang applies to the controller, not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --lang mex
# One rule for options (issue 10): an option without effect names the option
# it needs, contradictory options name both, and nothing is written.
expect_error "--k needs --sensitivity" --n 3 --rho 3 --k 3,3,1
expect_error "--format needs --sensitivity" --n 3 --rho 3 --format json
expect_error "--degrees-only needs --sensitivity" --n 3 --rho 3 --degrees-only
expect_error "--no-leading needs --sensitivity" --n 3 --rho 3 --no-leading
expect_error "--degrees-only and --no-leading" --n 3 --rho 3 --sensitivity eta1 --degrees-only --no-leading
expect_error "--stats and --sensitivity" --n 3 --rho 3 --sensitivity eta1 --stats
expect_error "--name is empty" --n 3 --rho 3 --name ""
expect_error "--name has no effect with --degrees-only" --n 3 --rho 3 --sensitivity eta1 --degrees-only --name ctl
expect_error "--sensitivity analyses the ideal design only, not --design robust" --n 3 --rho 3 --sensitivity eta1 --design robust
expect_error "--scalar applies to the controller, not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --scalar float
expect_error "--step applies to the controller, not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --step rk4
expect_error "--jacobian applies to the controller, not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --jacobian
expect_error "--scalar float is not available for --design robust" --n 4 --rho 2 --design robust --jacobian --lang c --scalar float
expect_error "--version takes no other option \(got --n\)" --version --n 3
# K(s) = s^n + k1 s^(n-1) + ... + kn must be Hurwitz: zero gains (the case
# that printed "not derived (--no-leading)"), a negative gain, k1 k2 = k3
# (roots on the imaginary axis) and k1 k2 < k3.
expect_error "--k: .*not Hurwitz" --n 3 --rho 3 --sensitivity eta1 --k 0,0,0
expect_error "--k: .*not Hurwitz" --n 3 --rho 3 --sensitivity eta1 --k 1,-1,1
expect_error "--k: .*not Hurwitz" --n 3 --rho 3 --sensitivity eta1 --k 1,1,1
expect_error "--k: .*not Hurwitz" --n 3 --rho 3 --sensitivity eta1 --k 1,1,2 --degrees-only
expect_error "--k: .*not Hurwitz" --n 1 --rho 1 --sensitivity y --k 0
# Issue 11: a known value the generated code cannot hold, and names that are
# keywords, alternative tokens, reserved, std or file-scope names of <cmath>.
expect_error "--known a0=1e999 overflows double" --n 3 --rho 3 --known a0=1e999
expect_error "--known a0=-1e999 overflows double" --n 3 --rho 3 --known a0=-1e999
expect_error "--known a1=1e-999 underflows to 0" --n 3 --rho 3 --known a1=1e-999
expect_error "--known a0=1e39 overflows float" --n 3 --rho 3 --known a0=1e39 --scalar float
expect_error "--known a0=1e-50 underflows to 0 in float" --n 3 --rho 3 --known a0=1e-50 --lang c --scalar float
expect_error "--known a0=1e999 overflows double" --n 3 --rho 3 --known a0=1e999 --sensitivity eta1
for kw in int std bitor and class restrict namespace main linux sqrt y0; do
  expect_error "--name '$kw' is a C/C\\+\\+ keyword" --n 3 --rho 3 --name "$kw"
done
expect_error "--name 'int' is a C/C\\+\\+ keyword" --n 3 --rho 3 --name int --lang c
expect_error "--name '_ctl' is reserved" --n 3 --rho 3 --name _ctl
expect_error "--name '_Ctl' is reserved" --n 3 --rho 3 --name _Ctl
expect_error "--name 'a__b' is reserved" --n 3 --rho 3 --name a__b
# Checks run before anything is derived: a bad input name at rho = 6.
expect_error "'zeta' is not an input of the control law" --n 6 --rho 6 --sensitivity zeta
# The true reason when there is no nu_{1,J}: for rho = 1, u does not depend
# on theta_hat[1] (b_m's estimate); nothing says --no-leading.
"$tfgen" --n 2 --rho 1 --sensitivity theta_hat1 --out "$tmp/i0" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
if [ $rc -ne 0 ] || ! grep -q "u does not depend on theta_hat\[1\]" "$tmp/stdout" || grep -q -- "--no-leading" "$tmp/stdout"; then
  echo "FAIL: I = 0 reason -> rc=$rc: $(cat "$tmp/stdout" "$tmp/stderr")"; fails=$((fails+1))
else echo "ok: I = 0 -> $(tail -1 "$tmp/stdout")"; fi
# Hurwitz gains pass: (s+1)^3 and s^3 + s^2 + s + 1/2 (k1 k2 > k3).
for k in 3,3,1 1,1,1/2; do
  "$tfgen" --n 3 --rho 3 --sensitivity eta1 --k "$k" --degrees-only >/dev/null 2>"$tmp/stderr" ||
    { echo "FAIL: Hurwitz --k $k refused: $(cat "$tmp/stderr")"; fails=$((fails+1)); }
done
# An output path that cannot be written: a regular file in the way.
touch "$tmp/file"
"$tfgen" --n 2 --rho 2 --out "$tmp/file/sub" 2>"$tmp/stderr"; rc=$?
if [ $rc -ne 2 ] || [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q "cannot create output directory" "$tmp/stderr"; then
  echo "FAIL: unwritable output -> rc=$rc $(cat "$tmp/stderr")"; fails=$((fails+1))
else echo "ok: unwritable output -> $(cat "$tmp/stderr")"; fi
# An empty --out (expect_error gives its own --out).
tfgen_abs=$(cd "$(dirname "$tfgen")" && pwd)/$(basename "$tfgen")
(cd "$tmp" && "$tfgen_abs" --n 2 --rho 2 --out "" >/dev/null 2>"$tmp/stderr"); rc=$?
if [ $rc -ne 2 ] || [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q -- "--out is empty" "$tmp/stderr" ||
   ls "$tmp"/*.hpp >/dev/null 2>&1; then
  echo "FAIL: empty --out -> rc=$rc $(cat "$tmp/stderr")"; fails=$((fails+1))
else echo "ok: empty --out -> $(cat "$tmp/stderr")"; fi
# A read-only directory (skipped when running as root, who can write anyway).
mkdir "$tmp/ro"; chmod 555 "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then
  "$tfgen" --n 2 --rho 2 --out "$tmp/ro" 2>"$tmp/stderr"; rc=$?
  if [ $rc -ne 2 ] || [ -n "$(ls -A "$tmp/ro")" ]; then echo "FAIL: read-only dir rc=$rc"; fails=$((fails+1)); fi
fi
# Help and version succeed.
"$tfgen" --help | grep -q "tfgen --n 3 --rho 3 --known a0=0 --out build/ctl" || { echo "FAIL: --help lacks the example"; fails=$((fails+1)); }
"$tfgen" --version | grep -qE "^tfgen [0-9]+\.[0-9]+\.[0-9]+$" || { echo "FAIL: --version"; fails=$((fails+1)); }
[ $fails -eq 0 ] && echo "all CLI error cases pass" || echo "$fails CLI error case(s) failed"
exit $((fails > 0))
