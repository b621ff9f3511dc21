#!/usr/bin/env bash
# Bad input: exit code 2, exactly one line on stderr naming the problem, and
# no file written.
set -u
tfgen=$1
tfsim=${2:-}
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
# --forward-jacobian: the C++ double variant of the ideal design, not with --jacobian.
expect_error "--jacobian and --forward-jacobian contradict" --n 3 --rho 3 --jacobian --forward-jacobian
for bad in "--lang c" "--lang mex" "--scalar float" "--design robust"; do
  expect_error "--forward-jacobian is available for the C\\+\\+ double variant" --n 3 --rho 3 --forward-jacobian $bad
done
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
# One rule for names (emit/names.hpp), a table: name, then why it is refused.
while read -r name why; do
  expect_error "--name '$name' $why" --n 3 --rho 3 --name "$name"
done <<'TABLE'
int is a C/C\+\+ keyword
class is a C/C\+\+ keyword
for is a C/C\+\+ keyword
restrict is a C/C\+\+ keyword
namespace is a C/C\+\+ keyword
char8_t is a C/C\+\+ keyword
co_await is a C/C\+\+ keyword
bitor is a C/C\+\+ keyword \(an alternative token
and is a C/C\+\+ keyword \(an alternative token
not is a C/C\+\+ keyword \(an alternative token
std is std or a name <cmath>
main is std or a name <cmath>
linux is std or a name <cmath>
sqrt is std or a name <cmath>
y0 is std or a name <cmath>
expf is std or a name <cmath>
M_PI is std or a name <cmath>
NAN is std or a name <cmath>
size_t is std or a name <cmath>
exit is std or a name <cmath>
_ctl is reserved \(a leading underscore is reserved at file scope
_Ctl is reserved \(an underscore and a capital letter
a__b is reserved \(a double underscore
3abc is not a C identifier
a-b is not a C identifier
TABLE
# --lang mex: the name is also a MATLAB/Octave function.
while read -r name why; do
  expect_error "--name '$name' is a MATLAB/Octave $why" --n 3 --rho 3 --lang mex --name "$name"
done <<'TABLE'
end keyword
function keyword
endfunction keyword
unwind_protect keyword
disp builtin
i builtin
j builtin
pi builtin
eps builtin
Inf builtin
NaN builtin
ans builtin
zeros builtin
size builtin
numel builtin
error builtin
TABLE
expect_error "--name '$(printf 'm%.0s' $(seq 64))' is longer than 63 characters" --n 3 --rho 3 --lang mex --name "$(printf 'm%.0s' $(seq 64))"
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
# The same rule for every name of a problem file, in every front end: the
# controller's name, states, inputs, parameters (tfgen lmi|sos|analyze) and
# theta (tfgen strict); one line naming the file, the key and the name.
convex() {  # convex FILE NAME STATES INPUTS F0 [PARAMETERS]
  printf '{"name": "%s", "states": [%s], "inputs": [%s], "f": [%s, "0"], "g": [["0"], ["1"]]%s}\n' \
    "$2" "$3" "$4" "$5" "${6:-}" >"$tmp/$1"
}
strict() {  # strict FILE NAME STATES THETA
  printf '{"name": "%s", "states": [%s], "theta": [%s], "phi": [["x1"]]}\n' "$2" "$3" "$4" >"$tmp/$1"
}
while read -r file name states inputs why; do
  convex "$file.json" "$name" "$states" "$inputs" '"x2"'
  expect_error "$file.json: $why" lmi "$tmp/$file.json"
done <<'TABLE'
c1 int "x1","x2" "u" name: 'int' is a C/C\+\+ keyword
c2 class "x1","x2" "u" name: 'class' is a C/C\+\+ keyword
c3 for "x1","x2" "u" name: 'for' is a C/C\+\+ keyword
c4 ok "double","float" "u" states: 'double' is a C/C\+\+ keyword
c5 ok "x1","float" "u" states: 'float' is a C/C\+\+ keyword
c6 ok "x1","t0" "u" states: 't0' is a temporary of the generated function
c7 ok "x1","in" "u" states: 'in' is an identifier of the generated function
c8 ok "x1","_X" "u" states: '_X' is reserved
c9 ok "x1","x2" "not" inputs: 'not' is a C/C\+\+ keyword
c10 ok "x1","x2" "std" inputs: 'std' is std or a name <cmath>
c11 _ok "x1","x2" "u" name: '_ok' is reserved \(a leading underscore is reserved at file scope
TABLE
printf '{"name": "ok", "states": ["x1", "x2"], "inputs": ["u"], "parameters": {"Pi": [0, 1]}, "f": ["x2", "0"], "g": [["0"], ["1"]]}\n' >"$tmp/c12.json"
expect_error "c12.json: parameters: 'Pi' is a function or constant of the expression parser" lmi "$tmp/c12.json"
expect_error "c1.json: name: 'int' is a C/C\+\+ keyword" sos "$tmp/c1.json"
# Every expression measured before GiNaC computes it (docs/convex.md "Size
# limits"), and a linearisation beyond the range of doubles: the key, never
# a runaway or CLN's "floating point overflow".
while read -r file f0 why; do
  convex "$file.json" ok '"x1","x2"' '"u"' "\"$f0\""
  expect_error "$file.json: f\[0\]: '.*' $why" sos "$tmp/$file.json"
done <<'TABLE'
size1 x2*(x1+1)^(9^9) is too large to read: its degree is above 200
size2 x2*7^(10^9) is too large to read: it holds a number of more than 65536 bits
size3 x2*(x1+x2+1)^150 is too large to read: its expansion has more than 10000 terms
size4 x2*factorial(10^7) *: factorial is not a supported function
size5 x2^x1 *: the exponent of a power must be a number
TABLE
convex overflow.json ok '"x1","x2"' '"u"' '"x2*exp(1000)"'
expect_error "f\[0\]: the linearisation at the origin is beyond the range of doubles" lmi "$tmp/overflow.json"
"$tfgen" analyze "$tmp/c4.json" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?  # analyze writes nothing (no --out)
if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && grep -q "c4.json: states: 'double' is a C/C++ keyword" "$tmp/stderr"; then
  echo "ok: tfgen analyze c4.json -> $(cat "$tmp/stderr")"; else echo "FAIL: analyze c4.json rc=$rc $(cat "$tmp/stderr")"; fails=$((fails+1)); fi
while read -r file name states theta why; do
  strict "$file.json" "$name" "$states" "$theta"
  expect_error "$file.json: $why" strict "$tmp/$file.json"
done <<'TABLE'
s1 class "x1" "t" name: 'class' is a C/C\+\+ keyword
s2 ok "x1","float" "t" states: 'float' is a C/C\+\+ keyword
s3 ok "x1" "_Theta" theta: '_Theta' is reserved
s4 ok "x1" "std" theta: 'std' is std or a name <cmath>
s5 ok "x1" "for" theta: 'for' is a C/C\+\+ keyword
TABLE
# --lang mex in every front end: the file's name or --name is a MATLAB function.
convex m1.json end '"x1","x2"' '"u"' '"x2"'
strict m2.json disp '"x1"' '"t"'
expect_error "m1.json: name: 'end' is a MATLAB/Octave keyword" lmi "$tmp/m1.json" --lang mex
expect_error "m1.json: name: 'end' is a MATLAB/Octave keyword" sos "$tmp/m1.json" --lang mex
expect_error "m2.json: name: 'disp' is a MATLAB/Octave builtin" strict "$tmp/m2.json" --lang mex
strict m3.json ok '"x1"' '"t"'
expect_error "--name 'function' is a MATLAB/Octave keyword" strict "$tmp/m3.json" --lang mex --name function
expect_error "--name 'int' is a C/C\+\+ keyword" strict "$tmp/m3.json" --name int
# Not too strict: borderline names that are not reserved compile, in C++ and
# in C (a state with a leading underscore and a small letter is a local).
convex b1.json int_ '"_x1","Double"' '"u"' '"Double"'
cxx=${CXX:-c++}; cc=${CC:-cc}
for lang in cpp c; do
  if "$tfgen" lmi "$tmp/b1.json" --lang $lang --out "$tmp/b1_$lang" >"$tmp/stdout" 2>"$tmp/stderr"; then
    if [ $lang = cpp ]; then printf '#include "int_.hpp"\nint main() { double in[2] = {1, 2}, out[1]; int_::eval(in, nullptr, out); return out[0] == out[0] ? 0 : 1; }\n' >"$tmp/b1_$lang/main.cpp"
      "$cxx" -std=c++17 -Wall -Werror -I"$tmp/b1_$lang" "$tmp/b1_$lang/main.cpp" -o "$tmp/b1_$lang/a.out" 2>"$tmp/stderr"
    else printf '#include "int_.h"\nint main(void) { double in[2] = {1, 2}, out[1]; int__eval(in, 0, out); return out[0] == out[0] ? 0 : 1; }\n' >"$tmp/b1_$lang/main.c"
      "$cc" -std=c99 -Wall -Werror -I"$tmp/b1_$lang" "$tmp/b1_$lang/main.c" -lm -o "$tmp/b1_$lang/a.out" 2>"$tmp/stderr"
    fi && "$tmp/b1_$lang/a.out" && echo "ok: borderline names int_, _x1, Double compile ($lang)" ||
      { echo "FAIL: borderline names do not compile ($lang): $(head -3 "$tmp/stderr")"; fails=$((fails+1)); }
  else echo "FAIL: borderline names refused ($lang): $(cat "$tmp/stderr")"; fails=$((fails+1)); fi
done
# Problem-file expressions: one line naming the file and the key, no GiNaC text.
convex e1.json ok '"x1","x2"' '"u"' '"1/0"'
convex e2.json ok '"x1","x2"' '"u"' '"x1/(x1-x1)"'
convex e3.json ok '"x1","x2"' '"u"' '"x2 + 1/x1"'
convex e4.json ok '"x1","x2"' '"u"' '"x2 + q"'
convex e5.json ok '"x1","x2"' '"u"' '"x2 +* 2"'
expect_error "e1.json: f\[0\]: '1/0' divides by zero$" lmi "$tmp/e1.json"
expect_error "e2.json: f\[0\]: 'x1/\(x1-x1\)' divides by zero$" lmi "$tmp/e2.json"
expect_error "e3.json: f\[0\]: 'x2 \+ 1/x1' is not defined at x = 0" lmi "$tmp/e3.json"
expect_error "e4.json: f\[0\]: undeclared symbol 'q'" lmi "$tmp/e4.json"
expect_error "e5.json: f\[0\]: cannot parse 'x2 \+\* 2' \(not an expression\)$" lmi "$tmp/e5.json"
strict e6.json ok '"x1"' '"t"'
sed -i 's/"phi": \[\["x1"\]\]/"phi": [["x1"]], "beta": "1\/(x1-x1)"/' "$tmp/e6.json"
expect_error "e6.json: beta: '1/\(x1-x1\)' divides by zero$" strict "$tmp/e6.json"
# JSON of the wrong shape: the key, not "[json.exception...]".
b='"name": "ok", "states": ["x1", "x2"], "inputs": ["u"], "f": ["x2", "0"], "g": [["0"], ["1"]]'
printf '{%s, "density": "x"}\n' "$b" >"$tmp/j1.json"
printf '{%s, "density": {"b": "x1^2", "alpha": 1, "c": {"monomials": ["x1"]}}}\n' "$b" >"$tmp/j2.json"
printf '{%s, "density": {"b": "x1^2", "alpha": 1, "c": {"monomials": [{"a": 1}]}}}\n' "$b" >"$tmp/j3.json"
expect_error "j1.json: density: must be an object" sos "$tmp/j1.json"
expect_error "j2.json: density.c.monomials\[0\]: must be a list of monomials" sos "$tmp/j2.json"
expect_error "j3.json: density.c.monomials\[0\]: must be a list of monomials" sos "$tmp/j3.json"
# Decimals in f are exact (0.5 = 1/2, as --check reads them): a polynomial
# for tfgen analyze, which refused it as "must be a polynomial".
printf '{"name": "d", "states": ["x1", "x2"], "f": ["-0.5*x1", "-1.5e0*x2"], "density": {"b": "x1^2 + x2^2", "alpha": "4", "a": "1"}}\n' >"$tmp/d0.json"
"$tfgen" analyze "$tmp/d0.json" >"$tmp/stdout" 2>"$tmp/stderr" && grep -q "P >= 0: certified" "$tmp/stdout" &&
  echo "ok: decimals in f read exactly" || { echo "FAIL: decimals in f: $(cat "$tmp/stderr")"; fails=$((fails+1)); }
convex d1.json ok '"x1","x2"' '"u"' '"0.5*x2"'
# One rule for options: an option given twice is refused (a list option is a
# list by design), in every subcommand.
expect_error "--n is given 2 times \(give it once\)" --n 3 --n 4 --rho 3
expect_error "--jacobian is given 2 times" --n 3 --rho 3 --jacobian --jacobian
expect_error "--name is given 2 times" --n 3 --rho 3 --name a --name b
expect_error "--decay is given 2 times" lmi "$tmp/d1.json" --decay 1 --decay 2
expect_error "--lang is given 2 times" sos "$tmp/d1.json" --lang c --lang c
expect_error "--scalar is given 2 times" strict "$tmp/m3.json" --scalar float --scalar double
expect_error "--out is given 2 times" --n 3 --rho 3 --out x
expect_error "--check is empty" sos "$tmp/d1.json" --check ""
expect_error "--certificate is empty" sos --certificate ""
expect_error "--out needs a synthesis, not --check or --certificate" sos "$tmp/d1.json" --check "u=-x1"
"$tfgen" sos --certificate "$tmp/none.json" --digits 3 >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && grep -q -- "--digits needs a synthesis" "$tmp/stderr"; then
  echo "ok: sos --certificate --digits -> $(cat "$tmp/stderr")"; else echo "FAIL: --digits with --certificate rc=$rc $(cat "$tmp/stderr")"; fails=$((fails+1)); fi
if [ -n "$tfsim" ]; then
  expect_tfsim() {  # expect_tfsim "pattern" args...: exit 2, one line, nothing written
    local pattern=$1; shift
    local out="$tmp/simout"; rm -rf "$out"
    "$tfsim" "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$?
    if [ $rc -ne 2 ] || [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -qE -- "$pattern" "$tmp/stderr" || [ -e "$out" ]; then
      echo "FAIL: tfsim $* -> rc=$rc, stderr: $(cat "$tmp/stderr")"; fails=$((fails+1))
    else echo "ok: tfsim $* -> $(cat "$tmp/stderr")"; fi
  }
  expect_tfsim "--samples needs --basin \(it has no effect without it\)" state "$tmp/d1.json" --samples 10
  expect_tfsim "--seed needs --basin" state "$tmp/d1.json" --seed 3
  expect_tfsim "--threads needs --basin" state "$tmp/d1.json" --threads 2
  expect_tfsim "--portrait-points needs --portrait" state "$tmp/d1.json" --portrait-points 4
  expect_tfsim "--rtol needs --integrator adaptive" state "$tmp/d1.json" --rtol 1e-6 --integrator rk4
  expect_tfsim "--atol needs --integrator adaptive" state "$tmp/d1.json" --atol 1e-6 --integrator rk4
  expect_tfsim "--t-end is given 2 times" state "$tmp/d1.json" --t-end 1 --t-end 2
  expect_tfsim "--t-end is given 2 times" --n 3 --rho 3 --plant b0=1,a2=1,a1=5,a0=0 --t-end 1 --t-end 2
  expect_tfsim "--t-end is given 2 times" strict "$tmp/m3.json" --controller "$tmp/none.hpp" --theta 1 --t-end 1 --t-end 2
  expect_tfsim "--quiet is given 2 times" state "$tmp/d1.json" --quiet --quiet
fi
# Help and version succeed.
"$tfgen" --help | grep -q "tfgen --n 3 --rho 3 --known a0=0 --out build/ctl" || { echo "FAIL: --help lacks the example"; fails=$((fails+1)); }
"$tfgen" --version | grep -qE "^tfgen [0-9]+\.[0-9]+\.[0-9]+$" || { echo "FAIL: --version"; fails=$((fails+1)); }
[ $fails -eq 0 ] && echo "all CLI error cases pass" || echo "$fails CLI error case(s) failed"
exit $((fails > 0))
