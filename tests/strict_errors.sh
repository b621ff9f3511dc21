#!/usr/bin/env bash
# tfgen strict on bad input: one line on stderr that starts "tfgen: error:"
# and names the problem, exit status 2, nothing on stdout, nothing written,
# and no library text (GiNaC's).
set -u
tfgen=$1; root=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
good='"name": "bad", "states": ["x1", "x2"], "theta": ["t"]'

# expect NAME PATTERN FILE-TEXT [OPTIONS...]: the error line must match PATTERN.
expect() {
  local name=$1 pattern=$2 text=$3; shift 3
  printf '%s' "$text" > "$tmp/$name.json"
  "$tfgen" strict "$tmp/$name.json" --out "$tmp/out_$name" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$? lines; lines=$(wc -l < "$tmp/stderr")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || [ -s "$tmp/stdout" ] || [ -e "$tmp/out_$name" ] ||
     ! grep -q '^tfgen: error: ' "$tmp/stderr" || ! grep -q -- "$pattern" "$tmp/stderr" ||
     grep -q 'eval()\|GiNaC\|::' "$tmp/stderr"; then
    echo "FAIL $name: exit $rc, $lines line(s): $(cat "$tmp/stderr")"; fails=$((fails+1))
  else
    echo "ok   $name: $(cat "$tmp/stderr")"
  fi
}

expect not_strict_phi 'phi\[1\]\[1\]: uses x2.*strict-feedback' "{$good, \"phi\": [[\"x2\"], [\"0\"]]}"
expect not_strict_f 'f\[1\]: uses x2, but the equation of x1' "{$good, \"f\": [\"x1*x2\", \"0\"], \"phi\": [[\"x1\"], [\"0\"]]}"
expect beta_zero 'beta: is identically zero' "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"beta\": \"0\"}"
expect beta_zero_normal 'beta: is identically zero' "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"beta\": \"x1*(x2 + 1) - x1*x2 - x1\"}"
expect beta_at_origin 'beta: vanishes at x = 0' "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"beta\": \"x1^2 + sin(x2)\"}"
expect beta_log_origin "beta: 'log(x1)' is not defined at x = 0 (log of 0: x1 = 0)" "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"beta\": \"log(x1)\"}"
# f, phi, beta defined and smooth at x = 0 (the design differentiates them; spec section 1).
expect phi_pole "phi\[1\]\[1\]: '1/x1' is not defined at x = 0 (division by zero: x1 = 0)" "{$good, \"phi\": [[\"1/x1\"], [\"0\"]]}"
expect phi_log "phi\[1\]\[1\]: 'log(x1)' is not defined at x = 0 (log of 0: x1 = 0)" "{$good, \"phi\": [[\"log(x1)\"], [\"0\"]]}"
expect phi_sqrt "phi\[1\]\[1\]: 'sqrt(x1)' is not smooth at x = 0 (sqrt at 0: x1 = 0, not differentiable" "{$good, \"phi\": [[\"sqrt(x1)\"], [\"0\"]]}"
expect phi_sinc "phi\[1\]\[1\]: 'sin(x1)/x1' is undefined at x = 0 as written (0/0: x1 = 0.*write it as a series or a polynomial" "{$good, \"phi\": [[\"sin(x1)/x1\"], [\"0\"]]}"
expect phi_cbrt "phi\[2\]\[1\]: 'x1\^(1/3)' is not smooth at x = 0 (\^(1/3) at 0" "{$good, \"phi\": [[\"x1\"], [\"x1^(1/3)\"]]}"
expect phi_log_negative "phi\[1\]\[1\]: 'log(x1 - 1)' is not defined at x = 0 (log of a negative number" "{$good, \"phi\": [[\"log(x1 - 1)\"], [\"0\"]]}"
expect f_pole_inner "f\[2\]: 'x2/(x1 + x2)' is undefined at x = 0 as written (0/0" "{$good, \"f\": [\"0\", \"x2/(x1 + x2)\"], \"phi\": [[\"x1\"], [\"0\"]]}"
expect beta_pole "beta: '1 + 1/sin(x2)' is not defined at x = 0 (division by zero: sin(x2) = 0)" "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"beta\": \"1 + 1/sin(x2)\"}"
expect literal_division "phi\[1\]\[1\]: 'x1 + 1/0' divides by zero" "{$good, \"phi\": [[\"x1 + 1/0\"], [\"0\"]]}"
expect literal_log0 "phi\[1\]\[1\]: 'log(0)\*x1' is not defined (a pole" "{$good, \"phi\": [[\"log(0)*x1\"], [\"0\"]]}"
expect undeclared "phi\\[1\\]\\[1\\]: undeclared symbol 'q' in 'q\\*x1'" "{$good, \"phi\": [[\"q*x1\"], [\"0\"]]}"
expect theta_in_f "f\[2\]: uses t: theta enters the plant only through phi' theta" "{$good, \"f\": [\"0\", \"t*x2\"], \"phi\": [[\"x1\"], [\"0\"]]}"
expect unsupported 'phi\[2\]\[1\]: abs(x1).*unsupported function' "{$good, \"phi\": [[\"x1\"], [\"abs(x1)\"]]}"
expect parse_error "phi\\[1\\]\\[1\\]: cannot parse 'x1 +'" "{$good, \"phi\": [[\"x1 +\"], [\"0\"]]}"
expect malformed 'is not valid JSON' "{$good, \"phi\": [[\"x1\"], [\"0\"]"
expect missing_phi 'phi: missing' "{$good}"
expect phi_shape 'phi\[2\]: must be a row of 1 expressions' "{$good, \"phi\": [[\"x1\"], [\"0\", \"1\"]]}"
expect phi_rows 'phi: must be 2 rows of 1 expressions' "{$good, \"phi\": [[\"x1\"]]}"
expect f_length 'f: must be a list of 2 expressions' "{$good, \"f\": [\"0\"], \"phi\": [[\"x1\"], [\"0\"]]}"
expect unknown_key 'gamma: unknown key' "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"gamma\": 1}"
expect wrong_design 'design: must be "strict-feedback"' "{$good, \"design\": \"lmi\", \"phi\": [[\"x1\"], [\"0\"]]}"
expect twice "'x1' is declared twice" '{"name": "bad", "states": ["x1", "x2"], "theta": ["x1"], "phi": [["x1"], ["0"]]}'
expect no_theta 'theta: must be a non-empty list' '{"name": "bad", "states": ["x1"], "theta": [], "phi": [[]]}'
expect bad_state_name "states: 'sin' is std or a name <cmath>" '{"name": "bad", "states": ["sin"], "theta": ["t"], "phi": [["1"]]}'
expect damping_type 'damping: must be true or false' "{$good, \"phi\": [[\"x1\"], [\"0\"]], \"damping\": 1}"
expect keyword_name "name: 'int' is a C/C++ keyword" '{"name": "int", "states": ["x1"], "theta": ["t"], "phi": [["x1"]]}'
expect not_object 'must be a JSON object' '[1, 2]'
# Bounded reading (every expression measured before GiNaC computes it) and
# values beyond the floating-point range at x = 0: the key, not CLN's text.
expect overflow_at_0 "phi\[1\]\[1\]: 'exp(exp(100)) + x1' cannot be evaluated at x = 0 (its value overflows" "{$good, \"phi\": [[\"exp(exp(100)) + x1\"], [\"0\"]]}"
expect underflow_at_0 "phi\[1\]\[1\]: 'exp(-exp(100)) + x1' cannot be evaluated at x = 0 (its value underflows" "{$good, \"phi\": [[\"exp(-exp(100)) + x1\"], [\"0\"]]}"
expect degree_9_9 "phi\[1\]\[1\]: 'x1\*(x1 + 1)^(9^9)' is too large to read: its degree is above 200" "{$good, \"phi\": [[\"x1*(x1 + 1)^(9^9)\"], [\"0\"]]}"
expect huge_number "f\[2\]: 'x2\*7^(10^9)' is too large to read: it holds a number of more than 65536 bits" "{$good, \"f\": [\"0\", \"x2*7^(10^9)\"], \"phi\": [[\"x1\"], [\"0\"]]}"
expect factorial "phi\[1\]\[1\]: 'factorial(10^7)\*x1': factorial is not a supported function" "{$good, \"phi\": [[\"factorial(10^7)*x1\"], [\"0\"]]}"
expect deep_signs "phi\[1\]\[1\]: '- - - .*' nests parentheses or signs more than 200 deep" "{$good, \"phi\": [[\"$(printf -- '- %.0s' $(seq 300))x1\"], [\"0\"]]}"
expect json_1e400 "is not valid JSON: the number '1e400' is beyond the range of a double" "{$good, \"phi\": [[\"x1\"], [1e400]]}"
# A constant the generated code's scalar cannot hold: not "inf" or "0.0" in the code.
expect constant_1e400 "a constant of the generated code, about 1e400, is beyond the range of double (--scalar)" "{$good, \"phi\": [[\"x1*10^400\"], [\"0\"]]}"
expect constant_1e-400 "a constant of the generated code, about 1e-400, is below the range of double (--scalar)" "{$good, \"phi\": [[\"x1*10^(-400)\"], [\"0\"]]}"
expect constant_float "a constant of the generated code, about 1e40, is beyond the range of float (--scalar)" "{$good, \"phi\": [[\"x1*10^40\"], [\"0\"]]}" --scalar float
ok="{$good, \"phi\": [[\"x1\"], [\"0\"]]}"
expect bad_step "--step 'midpoint' is not 'euler' or 'rk4'" "$ok" --step midpoint
expect bad_lang "--lang 'fortran' is not 'cpp', 'c' or 'mex'" "$ok" --lang fortran
expect bad_scalar "--scalar 'half' is not 'double' or 'float'" "$ok" --scalar half
expect bad_name "--name 'int' is a C/C++ keyword" "$ok" --name int
expect unknown_option 'unrecognised\|extras\|--frobnicate' "$ok" --frobnicate

# A file that does not exist.
"$tfgen" strict "$tmp/none.json" --out "$tmp/out_none" > /dev/null 2> "$tmp/stderr"
rc=$?
if [ $rc -ne 2 ] || ! grep -q "^tfgen: error: cannot read problem file" "$tmp/stderr" || [ -e "$tmp/out_none" ]; then
  echo "FAIL missing file: exit $rc: $(cat "$tmp/stderr")"; fails=$((fails+1))
else echo "ok   missing file: $(cat "$tmp/stderr")"; fi

# Smooth at 0 written so: accepted (the series of sin(x1)/x1, functions of positive arguments).
printf '%s' "{$good, \"f\": [\"0\", \"log(2 + x1) + sqrt(1 + x2^2)\"], \"phi\": [[\"1 - x1^2/6 + x1^4/120\"], [\"(1 + x1^2)^(1/3)\"]], \"beta\": \"1/(1 + x1^2)\"}" > "$tmp/smooth.json"
"$tfgen" strict "$tmp/smooth.json" --out "$tmp/out_smooth" > /dev/null 2> "$tmp/stderr" && [ -s "$tmp/out_smooth/bad.hpp" ] \
  && echo "ok   smooth at 0: accepted" || { echo "FAIL smooth at 0 refused: $(cat "$tmp/stderr")"; fails=$((fails+1)); }
# And the examples are accepted (the checks above are not simply refusing everything).
for f in "$root"/examples/strict/*.json; do
  "$tfgen" strict "$f" --plant --out "$tmp/good" > /dev/null 2>&1 || { echo "FAIL: $f refused"; fails=$((fails+1)); }
done
[ $fails -eq 0 ] && echo "ok: every bad input refused with one line and exit 2, nothing written"
exit $((fails > 0))
