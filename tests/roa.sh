#!/usr/bin/env bash
# tfgen roa (docs/roa.md): gamma against the best level min{V : V' = 0, x != 0}
# computed independently along rays (tests/roa_rays.py: within 1e-3 relative,
# never above) for Van der Pol and the x1 x2 < 1 system with the default V and
# x1^2 + x2^2; the x1 x2 system's certified sets inside {x1 x2 < 1} (sampled);
# Van der Pol's quartic V certifies a larger area than the quadratic, the
# sextic than the quartic, and samples of every certified set converge; a
# parameter box; the certificate checker against a tampered gamma, V, Gram
# entry, F and a certificate of another problem; bad input in one line; the
# monitor header compiles in C++ and C. Fast (seconds). Args: tfgen, the source tree.
set -u
tfgen=$1; src=$2; ex=$src/examples/roa
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
verdict() {  # WANT_RC PATTERN ARGS...: exit code and one stderr line matching PATTERN (or stdout for rc 0)
  local want=$1 pattern=$2; shift 2
  "$tfgen" roa "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ $rc -eq "$want" ] && [ "$(wc -l <"$tmp/err")" -le 1 ] && grep -qE -- "$pattern" "$tmp/err" "$tmp/out"; then
    ok "rc=$rc $(cat "$tmp/err")$([ -s "$tmp/err" ] || grep -m1 -E -- "$pattern" "$tmp/out" | head -c 120)"
  else bad "want rc=$want /$pattern/: tfgen roa $*: rc=$rc $(tail -2 "$tmp/out") $(cat "$tmp/err")"; fi
}
# best CERT: gamma <= the ray minimum and within 1e-3 of it
best() {
  local line; line=$($py "$src/tests/roa_rays.py" "$1")
  if $py -c "import sys; m, g = map(float, sys.argv[1:]); sys.exit(0 if g <= m and (m - g) <= 1e-3 * m else 1)" $line
  then ok "$2: gamma within 1e-3 of the ray minimum, not above (ray min, gamma: $line)"
  else bad "$2: ray min, gamma: $line"; fi
}
area() { $py -c "import json, sys; print(json.load(open(sys.argv[1]))['summary']['area'])" "$1"; }

# --- gamma against the best level ---
for case in "vdp||1" "vdp||3" "x1x2||1" "x1x2|x1^2 + x2^2|1" "x1x2|x1^2 + x2^2|2"; do
  IFS='|' read -r name V d <<<"$case"
  out=$tmp/$name-$d
  if "$tfgen" roa "$ex/$name.json" ${V:+--V "$V"} --d "$d" --out "$out" >"$tmp/log" 2>&1; then
    grep -q '^certified: V < gamma with gamma = ' "$tmp/log" || bad "$name: no 'certified:' line"
    best "$out/$name.roa.json" "$name V=${V:-default} d=$d"
    verdict 0 "^certificate holds" --certificate "$out/$name.roa.json" "$ex/$name.json"
  else bad "$name V=${V:-default}: $(tail -2 "$tmp/log")"; fi
done

# --- the V-s iteration: Van der Pol's quartic V certifies more than the quadratic, the sextic more than the quartic ---
prev=$(area "$tmp/vdp-1/vdp.roa.json"); prev_name=quadratic
for deg in 4 6; do
  if "$tfgen" roa "$ex/vdp.json" --degree $deg --out "$tmp/v$deg" >"$tmp/log" 2>&1; then
    a=$(area "$tmp/v$deg/vdp.roa.json")
    $py -c "import sys; sys.exit(0 if float(sys.argv[2]) > 1.05 * float(sys.argv[1]) else 1)" "$prev" "$a" \
      && ok "vdp: degree $deg area $a > $prev_name $prev" || bad "vdp: degree $deg area $a not above $prev_name $prev"
    verdict 0 "^certificate holds" --certificate "$tmp/v$deg/vdp.roa.json" "$ex/vdp.json"
    prev=$a; prev_name="degree $deg"
  else bad "vdp --degree $deg: $(tail -2 "$tmp/log")"; fi
done
"$tfgen" roa "$ex/x1x2.json" --degree 4 --out "$tmp/x4" >"$tmp/log" 2>&1 || bad "x1x2 --degree 4: $(tail -2 "$tmp/log")"

# --- x1 x2 < 1 is the region of attraction: the certified sets lie inside it (sampled) ---
for c in "$tmp/x1x2-1/x1x2.roa.json" "$tmp/x1x2-2/x1x2.roa.json" "$tmp/x4/x1x2.roa.json"; do
  $py - "$c" <<'PY' && ok "x1x2: 200000 samples of {V < gamma} all have x1 x2 < 1 ($(basename "$(dirname "$c")"))" || bad "x1x2: a sample of {V < gamma} with x1 x2 >= 1 ($c)"
import json, sys, numpy as np, sympy as sp
c = json.load(open(sys.argv[1])); x1, x2 = sp.symbols("x1 x2")
V = sp.lambdify((x1, x2), sp.sympify(c["V"].replace("^", "**")), "numpy")
rng = np.random.default_rng(1); p = rng.uniform(-4, 4, size=(200000, 2))
inside = V(p[:, 0], p[:, 1]) < float(sp.Rational(c["gamma"]))
sys.exit(0 if inside.sum() > 1000 and np.all(p[inside, 0] * p[inside, 1] < 1) else 1)
PY
done

# --- Van der Pol: every certified set inside the limit cycle: samples of {V < gamma} converge (RK4, t = 30) ---
for c in "$tmp/vdp-1/vdp.roa.json" "$tmp/v4/vdp.roa.json" "$tmp/v6/vdp.roa.json"; do
  [ -f "$c" ] || continue
  $py - "$c" <<'PY' && ok "vdp: 2000 samples of {V < gamma} converge ($(basename "$(dirname "$c")"))" || bad "vdp: a sample of {V < gamma} does not converge ($c)"
import json, sys, numpy as np, sympy as sp
c = json.load(open(sys.argv[1])); x1, x2 = sp.symbols("x1 x2")
V = sp.lambdify((x1, x2), sp.sympify(c["V"].replace("^", "**")), "numpy")
rng = np.random.default_rng(2); p = rng.uniform(-3, 3, size=(40000, 2))
p = p[V(p[:, 0], p[:, 1]) < float(sp.Rational(c["gamma"]))][:2000]
f = lambda z: np.stack([-z[:, 1], z[:, 0] + (z[:, 0] ** 2 - 1) * z[:, 1]], axis=1)
z, h = p.copy(), 0.01
for _ in range(3000):
    k1 = f(z); k2 = f(z + h / 2 * k1); k3 = f(z + h / 2 * k2); k4 = f(z + h * k3)
    z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
sys.exit(0 if len(p) > 500 and np.all(np.hypot(z[:, 0], z[:, 1]) < 1e-3) else 1)
PY
done

# --- a parameter box (Putinar multipliers) ---
cat >"$tmp/par.json" <<'EOF2'
{"name": "par", "states": ["x1", "x2"], "parameters": {"p": [1, 3]}, "f": ["-x1 + p*x1^2*x2", "-x2"]}
EOF2
verdict 0 "^certified: V < gamma" "$tmp/par.json" --V "x1^2 + x2^2" --out "$tmp/par"
verdict 0 "p in \[1, 3\]" --certificate "$tmp/par/par.roa.json" "$tmp/par.json"
cat >"$tmp/par2.json" <<'EOF2'
{"name": "par2", "states": ["x1", "x2"], "parameters": {"p": ["1/2", 2]}, "f": ["-p*x1 + x2", "-x2 + x1^2"]}
EOF2
verdict 0 "^certified: V < gamma" "$tmp/par2.json" --out "$tmp/par2"
verdict 0 "p in \[1/2, 2\]" --certificate "$tmp/par2/par2.roa.json" "$tmp/par2.json"

# --- the checker: tampered files ---
c=$tmp/vdp-1/vdp.roa.json
tamper() {  # NAME PYTHON: the certificate with one change
  $py -c "import json, sys; c = json.load(open(sys.argv[1])); $2; json.dump(c, open(sys.argv[2], 'w'))" "$c" "$tmp/$1.json"
}
tamper gamma "c['gamma'] = str(int(c['gamma'].split('/')[0]) + 1) + '/' + c['gamma'].split('/')[1]"
tamper V "c['V'] = c['V'] + ' + 1/1000*x1^4'"
tamper gram "c['blocks'][0]['gram'][1][1] = c['blocks'][0]['gram'][1][1] + ' + 0'; c['blocks'][0]['gram'][1][1] = str(eval(c['blocks'][0]['gram'][1][1].split(' ')[0].replace('/', '*1.0/')) + 1e-9)"
tamper F "c['F'][1] = c['F'][1] + ' + 1/100*x1^3'"
verdict 3 "^tfgen: not established: certificate rejected: blocks: \(R1\)" --certificate "$tmp/gamma.json"
verdict 3 "^tfgen: not established: certificate rejected: V_positive" --certificate "$tmp/V.json"
verdict 3 "^tfgen: not established: certificate rejected: blocks" --certificate "$tmp/gram.json"
verdict 3 "^tfgen: not established: certificate rejected: blocks: \(R1\)" --certificate "$tmp/F.json"
verdict 2 "^tfgen: error: --certificate: .*a certificate of another problem: its F\[1\]" --certificate "$tmp/F.json" "$ex/vdp.json"
verdict 2 "^tfgen: error: --certificate: .*a certificate of another problem: its F\[0\]" --certificate "$tmp/x1x2-1/x1x2.roa.json" "$ex/vdp.json"

# --- bad input: one line, exit 2, nothing written ---
printf '{"name": "s", "states": ["x1", "x2"], "f": ["-sin(x1)", "-x2"]}\n' >"$tmp/sin.json"
printf '{"name": "u", "states": ["x1", "x2"], "f": ["x1 + x2", "-x2"]}\n' >"$tmp/unstable.json"
verdict 2 "f\[0\]: .*not a polynomial.*sum-of-squares certificate cannot certify it" "$tmp/sin.json" --out "$tmp/no"
verdict 2 "not Hurwitz \(eigenvalue 1\+0i\)" "$tmp/unstable.json" --out "$tmp/no"
verdict 2 "^tfgen: error: --V: V is not positive definite" "$ex/vdp.json" --V "x1^2 - x2^2" --out "$tmp/no"
verdict 2 "^tfgen: error: --V: V\(0\) must be 0" "$ex/vdp.json" --V "x1^2 + x2^2 + 1" --out "$tmp/no"
printf '{"name": "q", "states": ["x1", "x2"], "f": ["-x1 + x1^3*x2^2", "-x2"]}\n' >"$tmp/quintic.json"
verdict 2 "^tfgen: error: --d: 1 is too small" "$tmp/quintic.json" --V "x1^2 + x2^2" --d 1 --out "$tmp/no"
# x1^2 + x2^2 is no Lyapunov function of Van der Pol: V' = -2 x2^2 + 2 x1^2 x2^2 is only semidefinite near 0
verdict 2 "^tfgen: error: --V: V' is not negative definite near 0" "$ex/vdp.json" --V "x1^2 + x2^2" --out "$tmp/no"
verdict 2 "^tfgen: error: inputs: the problem has inputs: give the controller" "$src/examples/convex/ex6_4.json" --out "$tmp/no"
verdict 2 "^tfgen: error: --u: 'v=-x1' must be INPUT=EXPR" "$src/examples/convex/ex6_4.json" --u "v=-x1" --out "$tmp/no"
verdict 2 "^tfgen: error: --degree: must be 2, 4 or 6" "$ex/vdp.json" --degree 3 --out "$tmp/no"
verdict 2 "^tfgen: error: --d: must be 1..10" "$ex/vdp.json" --d 0 --out "$tmp/no"
verdict 2 "^tfgen: error: --jacobian: the monitor" "$ex/vdp.json" --jacobian --out "$tmp/no"
verdict 2 "^tfgen: error: --shape needs --degree" "$ex/vdp.json" --shape "x1^2 + x2^2" --out "$tmp/no"
[ -e "$tmp/no" ] && bad "bad input wrote $tmp/no" || ok "bad input wrote nothing"

# --- a controller from --u and from a tfgen lmi header; the "roa" section of a problem file ---
verdict 0 "^certified: V < gamma" "$src/examples/convex/ex6_4.json" --u "u=-2*x1 - 2*x2" --out "$tmp/u"
"$tfgen" lmi "$src/examples/convex/ex6_4.json" --out "$tmp/lmi" >/dev/null 2>&1 || bad "tfgen lmi ex6_4"
verdict 0 "^closed loop \(the controller .*ex6_4.hpp \(lmi\)\)" "$src/examples/convex/ex6_4.json" --controller "$tmp/lmi/ex6_4.hpp" --out "$tmp/lmir"
verdict 0 "F the closed loop of" --certificate "$tmp/lmir/ex6_4.roa.json" "$src/examples/convex/ex6_4.json"
$py -c "import json, sys; c = json.load(open(sys.argv[1])); c['u'][0] = c['u'][0] + ' - 1/10*x1'; json.dump(c, open(sys.argv[2], 'w'))" "$tmp/lmir/ex6_4.roa.json" "$tmp/u_tampered.json"
verdict 2 "a certificate of another problem: its F\[1\] \(the closed loop f \+ g u\) differs" --certificate "$tmp/u_tampered.json" "$src/examples/convex/ex6_4.json"
$py -c "import json, sys; d = json.load(open(sys.argv[1])); d['roa'] = {'V': 'x1^2 + x2^2', 'd': 2}; json.dump(d, open(sys.argv[2], 'w'))" "$ex/x1x2.json" "$tmp/sec.json"
verdict 0 "^V = x2\^2 \+ x1\^2  \(V given, d = 2\)" "$tmp/sec.json" --out "$tmp/sec"
$py -c "import json, sys; d = json.load(open(sys.argv[1])); d['roa'] = {'colour': 1}; json.dump(d, open(sys.argv[2], 'w'))" "$ex/x1x2.json" "$tmp/sec_bad.json"
verdict 2 "^tfgen: error: .*sec_bad.json: roa.colour: unknown key" "$tmp/sec_bad.json" --out "$tmp/no2"
[ -e "$tmp/no2" ] && bad "a bad roa section wrote $tmp/no2" || ok "a bad roa section wrote nothing"

# --- the monitor in C++ and C ---
"$tfgen" roa "$ex/vdp.json" --lang c --scalar float --out "$tmp/mc" >/dev/null 2>&1 || bad "--lang c --scalar float"
printf '#include "vdp_roa.hpp"\nint main() { double x[2] = {0.1, 0.2}, y[2] = {3, 0}; return vdp_roa::inside(x) && !vdp_roa::inside(y) ? 0 : 1; }\n' >"$tmp/m.cpp"
printf '#include "vdp_roa.h"\nint main(void) { float x[2] = {0.1f, 0.2f}; return vdp_roa_inside(x) ? 0 : 1; }\n' >"$tmp/m.c"
if c++ -std=c++17 -Wall -Werror -I"$tmp/vdp-1" "$tmp/m.cpp" -o "$tmp/mcpp" && "$tmp/mcpp" &&
   cc -std=c99 -Wall -Wextra -Werror -I"$tmp/mc" "$tmp/m.c" -o "$tmp/mcc" && "$tmp/mcc"
then ok "the monitor compiles and inside() answers in C++ (double) and C (float)"; else bad "the monitor headers"; fi

[ $fails -eq 0 ] && echo "roa: all passed" || echo "roa: $fails failed"
exit $((fails > 0))
