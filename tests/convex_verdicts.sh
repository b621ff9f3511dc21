#!/usr/bin/env bash
# The verdicts of tfgen sos / --certificate / --check / analyze (docs/convex.md
# "Verdicts and exit codes"): certified 0, refuted 1, bad input 2, not
# established 3. The certificate checker rejects a certificate with each
# hypothesis of Theorem 6 broken in turn, a hand-written certificate of the
# unstable x' = x, and a certificate of another problem. Fast (seconds).
# Args: tfgen, the source tree.
set -u
tfgen=$1; src=$2; ex=$src/examples/convex
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
# verdict WANT_RC PATTERN ARGS...: tfgen ARGS exits WANT_RC and its last stderr line matches PATTERN (one line)
verdict() {
  local want=$1 pattern=$2; shift 2
  "$tfgen" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ $rc -eq "$want" ] && [ "$(wc -l <"$tmp/err")" -le 1 ] && grep -qE -- "$pattern" "$tmp/err" "$tmp/out"; then
    ok "rc=$rc $(cat "$tmp/err")$([ -s "$tmp/err" ] || head -c 100 "$tmp/out")"
  else bad "want rc=$want /$pattern/: tfgen $*: rc=$rc $(tail -2 "$tmp/out") $(cat "$tmp/err")"; fi
}

"$tfgen" sos "$ex/ex6_4.json" --out "$tmp/s" >/dev/null 2>&1 || bad "sos ex6_4"
"$tfgen" sos "$ex/ex7_3.json" --out "$tmp/e73" >/dev/null 2>&1 || bad "sos ex7_3"
c64=$tmp/s/ex6_4.certificate.json; c73=$tmp/e73/ex7_3.certificate.json

# --- certified, and the problem's identity ---
verdict 0 "^certificate holds: every hypothesis" sos --certificate "$c64"
verdict 0 "^certificate holds: .*p in \[7/10, 13/10\]" sos "$ex/ex7_3.json" --certificate "$c73"
verdict 0 "^certificate holds" sos "$ex/ex6_4.json" --certificate "$c64"
verdict 2 "^tfgen: error: --certificate: '.*ex7_3.certificate.json' is a certificate of another problem: its parameters differs from .*ex6_4.json$" \
  sos "$ex/ex6_4.json" --certificate "$c73"
$py - "$ex/ex6_4.json" "$tmp/p_f.json" "$tmp/p_alpha.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["f"][0] = "x2 - x1^3 + 2*x1^2"; json.dump(d, open(sys.argv[2], "w"))
d = json.load(open(sys.argv[1])); d["density"]["alpha"] = 5; json.dump(d, open(sys.argv[3], "w"))
PY
verdict 2 "another problem: its f\[0\] differs from" sos "$tmp/p_f.json" --certificate "$c64"
verdict 2 "another problem: its alpha differs from" sos "$tmp/p_alpha.json" --certificate "$c64"
# The same problem written differently (terms reordered, 4.0 for 4) is the same problem.
$py - "$ex/ex6_4.json" "$tmp/p_same.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["f"][0] = "x1^2 + x2 - x1^3"; d["density"]["alpha"] = "8/2"; json.dump(d, open(sys.argv[2], "w"))
PY
verdict 0 "^certificate holds" sos "$tmp/p_same.json" --certificate "$c64"

# --- x' = x (unstable), b = x1^2 + x2^2, alpha = 1/2: G = b is a sum of squares, but rho f/|x| is not integrable ---
cat >"$tmp/xdot_x.json" <<'EOF'
{"states": ["x1", "x2"], "parameters": [], "parameter_boxes": {}, "inputs": [], "f": ["x1", "x2"], "g": [[], []],
 "h": "1", "b": "x1^2 + x2^2", "alpha": "1/2", "a": "1", "c": [],
 "blocks": [{"weight": "1", "basis": ["x1", "x2"], "gram": [["1", "0"], ["0", "1"]]}], "pruned": [], "problem_hash": "none"}
EOF
verdict 3 "^tfgen: not established: certificate rejected: integrability .*alpha\*2 = 1 <= D - 1 \+ n = 2 \(D = 1, n = 2\)" \
  sos --certificate "$tmp/xdot_x.json"
# x' = 0, alpha 1: integrable, G = 0 = x1*0*x1 "holds", but div(rho f) = 0 is not > 0 almost everywhere.
$py - "$tmp/xdot_x.json" "$tmp/zero.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); c["f"] = ["0", "0"]; c["alpha"] = "1"; c["blocks"][0]["gram"] = [["0", "0"], ["0", "0"]]
json.dump(c, open(sys.argv[2], "w"))
PY
verdict 3 "certificate rejected: G is identically 0" sos --certificate "$tmp/zero.json"

# --- each hypothesis broken in turn, from the good certificates: rejected (exit 3), naming the hypothesis ---
$py - "$c64" "$c73" "$tmp" <<'PY'
import json, sys
from fractions import Fraction
c64, c73, d = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3]
def out(name, base, f):
    w = json.loads(json.dumps(base)); f(w); json.dump(w, open(f"{d}/{name}.json", "w"))
def setk(k, v): return lambda w: w.__setitem__(k, v)
out("b_indefinite", c64, setk("b", "3*x1^2 + 2*x1*x2 - 2*x2^2"))
out("b_quartic", c64, setk("b", "x1^4 + x2^2"))
out("b_param", c73, setk("b", "3*x1^2 + 2*x1*x2 + 2*p*x2^2"))
out("alpha_small", c64, setk("alpha", "1"))
out("alpha_negative", c64, setk("alpha", "-4"))
out("a_negative", c64, setk("a", "-1"))
out("a_state", c64, setk("a", "x1"))
out("h_sign", c64, setk("h", "1 - x1^2"))
out("h_zero", c64, setk("h", "x1^2"))
def f0(w): w["f"][1] = "1"
out("f_origin", c64, f0)
def c0(w): w["c"][0] += " + 1/10"
out("F_origin", c64, c0)
def gram(w): q = w["blocks"][0]["gram"]; q[0][0] = str(-Fraction(q[0][0]))
out("gram_indefinite", c64, gram)
# the identity kept: (x1*x2)^2 = x1^2 * x2^2, so Q[3][3] -> -Q[3][3] with Q[2][4] = Q[4][2] += Q[3][3]
# leaves z'Qz unchanged; only Q >= 0 fails
def gram_id(w):
    b = w["blocks"][0]; q = b["gram"]; t = Fraction(q[3][3])
    assert b["basis"][2:5] == ["x1^2", "x1*x2", "x2^2"] and t > 0
    q[2][4] = q[4][2] = str(Fraction(q[2][4]) + t); q[3][3] = str(-t)
out("gram_identity_kept", c64, gram_id)
def ident(w): q = w["blocks"][0]["gram"]; q[0][1] = q[1][0] = str(Fraction(q[0][1]) + Fraction(1, 1000))
out("identity", c64, ident)
def box(w): w["parameter_boxes"]["p"] = ["7/10", "14/10"]
out("box", c73, box)
out("hash", c64, setk("problem_hash", "fnv1a64:0000000000000000"))
def weight(w): w["blocks"][1]["weight"] = "x1^2*(p - 7/10)"
out("weight", c73, weight)
PY
for case in "b_indefinite|b: is not positive definite" "b_quartic|b: only quadratic forms" "b_param|b: must not depend on the parameter p" \
            "alpha_small|integrability .*alpha\*2 = 2 <= D - 1 \+ n = 4" "alpha_negative|alpha: must be positive" \
            "a_negative|a: a\(0\) must be > 0" "a_state|a: a\(0\) must be > 0" "h_sign|h: positivity is proved only" "h_zero|h: h\(0\) must be > 0" \
            "f_origin|f\[1\]\(0, p\) must be 0" "F_origin|F = f a \+ g c\[1\]\(0, p\) must be 0" \
            "gram_indefinite|not positive semidefinite: pivot 1 is negative" \
            "gram_identity_kept|a Gram matrix is not positive semidefinite: pivot 4 is negative" "identity|the identity G = .* does not hold" \
            "box|misses parameter_boxes.p \[7/10, 7/5\]" "hash|problem_hash is not the hash" "weight|neither a positive constant"; do
  f=${case%%|*}; why=${case#*|}
  verdict 3 "^tfgen: not established: certificate rejected: .*$why" sos --certificate "$tmp/$f.json"
done
# malformed: bad input (exit 2), naming the file and the key
$py - "$c64" "$tmp/nob.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); del c["b"]; json.dump(c, open(sys.argv[2], "w"))
PY
verdict 2 "^tfgen: error: --certificate: '.*nob.json': b: missing$" sos --certificate "$tmp/nob.json"
printf '{' >"$tmp/broken.json"
verdict 2 "^tfgen: error: --certificate: '.*broken.json' is not valid JSON$" sos --certificate "$tmp/broken.json"
verdict 2 "^tfgen: error: --certificate is empty \(give a certificate file\)" sos --certificate ""

# --- numerical only: not established (exit 3), the files written and the manifest marked numerical.
# sos no longer ends there from a problem file: synthesize() returns only a controller whose Gram
# matrix is exact, input validation enforces every other hypothesis of the checker, and when every
# retry fails it ends not established before writing anything (tests/convex_solver.sh). lmi still
# does: the pendulum with decay 10000 gives a K (||K|| ~ 1e16) whose Lyapunov inequality fails
# exactly (pivot 3 negative).
$py - "$ex/pendulum.json" "$tmp/p10k.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["lmi"]["decay"] = 10000; d["lmi"]["objective"] = "feasibility"; json.dump(d, open(sys.argv[2], "w"))
PY
"$tfgen" lmi "$tmp/p10k.json" --out "$tmp/p10k" >"$tmp/p10k.txt" 2>"$tmp/p10k.err"; rc=$?
if [ $rc -eq 3 ] && [ "$(wc -l <"$tmp/p10k.err")" -eq 1 ] \
   && grep -qF "exact LDL^T: fails, -(P(A+BK) + (A+BK)'P + 2 lambda P): pivot 3 is negative" "$tmp/p10k.txt" \
   && grep -qxF "tfgen: not established: the synthesised K has no exact certificate (numerical only: -(P(A+BK) + (A+BK)'P + 2 lambda P): pivot 3 is negative); its files are written, marked numerical" "$tmp/p10k.err" \
   && [ -s "$tmp/p10k/pendulum.hpp" ] && grep -q '"certified": "numerical"' "$tmp/p10k/pendulum.json"; then
  ok "lmi decay 10000: numerical only, exit 3, files written, manifest numerical"
else bad "lmi decay 10000: rc=$rc $(tail -2 "$tmp/p10k.txt") $(cat "$tmp/p10k.err")"; fi
# --check of a controller with no exact certificate and no point with G < 0: not established, saying
# what was tried. Example 6.4 with c of degrees 1..7 (alpha 5); u7 is the controller tfgen sos emitted
# for it before the synthesis retries (then "numerical only: pivot 6 is negative"; the retries now
# certify another), hard-coded from c[0] of that run's ex6_4.certificate.json.
$py - "$ex/ex6_4.json" "$tmp/d7.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["density"]["c"]["degrees"] = [1, 2, 3, 4, 5, 6, 7]; d["density"]["alpha"] = 5
json.dump(d, open(sys.argv[2], "w"))
PY
u7="-29011/50000*x2 - 11801/10000*x1 - 75711/1000000*x2^3 - 3043/250000000000*x2^4 - 23909/50000000000000000*x2^5"
u7="$u7 - 43013/100000000000000000*x1*x2^4 - 1979/5000000000000000*x1^2*x2^3 - 37717/100000000000000000*x1^3*x2^2"
u7="$u7 - 4901/25000000000000000*x1^4*x2"
verdict 3 "^tfgen: not established: no certificate \(the Gram search .*pivot 6 is negative\) and no counterexample: the degree-2 part of G sampled .* G >= 0 at each$" \
  sos "$tmp/d7.json" --check "u=$u7"

# --- --check: refuted next to the origin, exactly; bad input ---
"$tfgen" sos "$ex/ex6_4.json" --check "u=-1.22*x1 - 0.57*x2 - 0.129*x2^3" >"$tmp/chk.txt" 2>"$tmp/chk.err"; rc=$?
if [ $rc -eq 1 ] && grep -q "^counterexample: x1=0, x2=0.1, G=-7.1e-05 (exactly -71/1000000); the degree-2 part of G is negative" "$tmp/chk.txt" \
   && grep -q "^tfgen: refuted: G < 0 at x1=0, x2=0.1" "$tmp/chk.err"; then ok "thesis 6.4 controller refuted next to 0: $(head -c 80 "$tmp/chk.txt")"
else bad "check thesis: rc=$rc $(cat "$tmp/chk.txt" "$tmp/chk.err")"; fi
# G(0, x2) = x2^2 (129 x2^2 - 2)/100 for this controller, recomputed in SymPy from (6.18)
$py - <<'PY' && ok "SymPy: G(0, 1/10) = -71/1000000, G(0, x2) = x2^2 (129 x2^2 - 2)/100" || bad "SymPy G of the thesis 6.4 controller"
import sympy as sp
x1, x2 = sp.symbols("x1 x2"); X = [x1, x2]
c = -sp.Rational("1.22") * x1 - sp.Rational("0.57") * x2 - sp.Rational("0.129") * x2**3
b = 3*x1**2 + 2*x1*x2 + 2*x2**2; F = [x2 - x1**3 + x1**2, c]
G = sp.expand(b * sum(sp.diff(F[i], X[i]) for i in range(2)) - 4 * sum(sp.diff(b, X[i]) * F[i] for i in range(2)))
assert sp.expand(G.subs(x1, 0) - x2**2 * (129 * x2**2 - 2) / 100) == 0
assert G.subs({x1: 0, x2: sp.Rational(1, 10)}) == sp.Rational(-71, 1000000)
PY
verdict 2 "^tfgen: error: --check is empty \(give the controller" sos "$ex/ex6_4.json" --check "" --out "$tmp/empty"
[ ! -e "$tmp/empty" ] && ok "--check '': nothing written" || bad "--check '' wrote $tmp/empty"

# --- analyze: certified 0; not established 3 (P >= 0 not certified, or integrability fails); a not positive: 2 ---
verdict 0 "^P >= 0: certified" analyze "$ex/ex6_2.json"
sed 's/"alpha": 2/"alpha": 1/' "$ex/ex6_2.json" >"$tmp/a1.json"
verdict 3 "^tfgen: not established: the integrability condition of spec 3.3 fails: alpha\*2 = 2 <= D - 1 \+ n = 3" analyze "$tmp/a1.json"
# alpha 3: div(rho f) = (8 - 2 x1)/|x|^6 < 0 for x1 > 4: refuted at a rational point, P checked here in SymPy
sed 's/"alpha": 2/"alpha": 3/' "$ex/ex6_2.json" >"$tmp/a3.json"
verdict 1 "^tfgen: refuted: P < 0 at x1=.*, x2=.*, exactly -[0-9/]+ \(a rational point" analyze "$tmp/a3.json"
$py - "$tmp/err" <<'PY' && ok "SymPy: P(x) = b div f - 3 grad b . f at the point is the printed negative value" || bad "analyze counterexample not confirmed"
import re, sys, sympy as sp
t = open(sys.argv[1]).read()
x1, x2 = sp.symbols("x1 x2"); X = [x1, x2]
f = [-2*x1 + x1**2 - x2**2, -2*x2 + 2*x1*x2]; b = x1**2 + x2**2
P = b * sum(sp.diff(f[i], X[i]) for i in range(2)) - 3 * sum(sp.diff(b, X[i]) * f[i] for i in range(2))
pt = {k: sp.Rational(v) for k, v in re.findall(r"(x1|x2)=(-?[0-9.e+-]+)", t)}
v = sp.Rational(re.search(r"exactly (-?[0-9/]+)", t).group(1))
assert P.subs({x1: pt["x1"], x2: pt["x2"]}) == v < 0, (pt, v)
PY
verdict 1 "^counterexample: x1=.*P=-" analyze "$tmp/a3.json"
sed 's/"a": "1"/"a": "x1"/' "$ex/ex6_2.json" >"$tmp/ax.json"
verdict 2 "^tfgen: error: density.a: a\(0\) must be > 0" analyze "$tmp/ax.json"

echo "$fails failure(s)"
[ $fails -eq 0 ]
