#!/usr/bin/env bash
# Convex synthesis (issue 12): Example 6.1 (LMI), Example 6.4 (SOS) against
# the SymPy + cvxopt peer, the exact certificate and its checker, --check on
# the thesis's printed controller, the emitted headers compiled strictly and
# evaluated, bad input (exit 2, one line, nothing written), infeasible (not
# established, exit 3; tests/convex_verdicts.sh has the verdicts in full).
set -u
tfgen=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }

# --- Example 6.1: u = Kx, checked by the tool and again here ---
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --out "$tmp/p" >"$tmp/lmi.txt" 2>&1 && grep -q "exact LDL^T: holds" "$tmp/lmi.txt"; then ok "lmi pendulum"; else bad "lmi pendulum: $(cat "$tmp/lmi.txt")"; fi
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --decay 1 --out "$tmp/p1" >"$tmp/lmi1.txt" 2>&1 && grep -q "exact LDL^T: holds" "$tmp/lmi1.txt"; then ok "lmi pendulum --decay 1"; else bad "lmi decay: $(cat "$tmp/lmi1.txt")"; fi
# eigenvalues of A+BK left of -1, recomputed from the printed A, B and the manifest's K
$py - "$tmp/lmi1.txt" "$tmp/p1/pendulum.json" <<'PY' && ok "decay: eig(A+BK) < -1 (SymPy, roots of the characteristic polynomial)" || bad "decay eigenvalues"
import json, re, sys, sympy as sp
txt = open(sys.argv[1]).read().splitlines()
def mat(tag, rows):
    i = next(k for k, l in enumerate(txt) if l.startswith(tag))
    return sp.Matrix([[sp.Rational(v) for v in re.findall(r"[-0-9.e+]+", l.split("[")[1])] for l in txt[i:i+rows]])
A, B = mat("A =", 4), mat("B =", 4)
K = sp.Matrix([[sp.Rational(v) for v in row] for row in json.load(open(sys.argv[2]))["controller"]["K"]])
s = sp.symbols("s")
ev = sp.Poly((A + B * K).charpoly(s).as_expr(), s).nroots(n=30, maxsteps=200)
sys.exit(0 if max(sp.re(e) for e in ev) < -1 else 1)
PY

# A gain bound: ||K|| <= 100, recomputed here from the manifest's K; an impossible one: not established (exit 3), nothing written.
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --gain-bound 100 --out "$tmp/pg" >"$tmp/lmig.txt" 2>&1 && grep -q "exact LDL^T: holds" "$tmp/lmig.txt"; then ok "lmi pendulum --gain-bound 100"; else bad "lmi gain bound: $(cat "$tmp/lmig.txt")"; fi
$py - "$tmp/pg/pendulum.json" <<'PY' && ok "gain bound: ||K|| <= 100 (SymPy: the largest eigenvalue of K K' <= 100^2)" || bad "gain bound: ||K||"
import json, sys, sympy as sp
K = sp.Matrix([[sp.Rational(v) for v in row] for row in json.load(open(sys.argv[1]))["controller"]["K"]])
s = sp.symbols("s")
ev = sp.Poly((K * K.T).charpoly(s).as_expr(), s).nroots(n=30)
sys.exit(0 if max(sp.re(e) for e in ev) <= 100**2 else 1)
PY
"$tfgen" lmi "$src/examples/convex/pendulum.json" --gain-bound 1 --out "$tmp/pg1" >"$tmp/lmig1.txt" 2>&1; rc=$?
if [ $rc -eq 3 ] && grep -q "no state feedback with decay rate 0 and ||K|| <= 1 found" "$tmp/lmig1.txt" && [ ! -e "$tmp/pg1" ]; then ok "lmi --gain-bound 1: none found, exit 3"; else bad "lmi --gain-bound 1: rc=$rc $(cat "$tmp/lmig1.txt")"; fi

# --- Example 6.4 ---
if "$tfgen" sos "$src/examples/convex/ex6_4.json" --out "$tmp/s" >"$tmp/sos.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/sos.txt"; then ok "sos ex6_4 exact"; else bad "sos ex6_4: $(cat "$tmp/sos.txt")"; fi
$py "$src/tests/convex_peer.py" >"$tmp/peer.json" || bad "peer failed"
$py - "$tmp/s/ex6_4.json" "$tmp/peer.json" <<'PY' && ok "ex6_4 support {x1, x2, x2^3}, within 1% of the peer" || bad "ex6_4 against the peer"
import json, sys
m = json.load(open(sys.argv[1])); peer = json.load(open(sys.argv[2]))["coefficients"]
l1 = {e["monomial"]: e["value"] for e in m["controller"]["l1_optimum"]}
big = {k for k, v in l1.items() if abs(v) >= 1e-6}
assert big == {"x1", "x2", "x2^3"}, big
for k in big: assert abs(l1[k] - peer[k]) <= 0.01 * abs(peer[k]), (k, l1[k], peer[k])
emitted = {e["monomial"]: e["printed"] for e in m["controller"]["coefficients"]}
assert set(emitted) == big, emitted
n1, n2 = sum(abs(v) for v in emitted.values()), sum(abs(peer[k]) for k in big)
assert n1 <= 1.0101 * n2, (n1, n2)   # the interior point: l1 grown by at most 1 % (spec 3.4), plus rounding
assert m["certificate"]["certified"] == "exact"
PY
cert="$tmp/s/ex6_4.certificate.json"
if "$tfgen" sos --certificate "$cert" >/dev/null; then ok "certificate re-checked"; else bad "certificate rejected"; fi
$py - "$cert" "$tmp/wrong_gram.json" "$tmp/wrong_c.json" <<'PY'
import json, sys
from fractions import Fraction
c = json.load(open(sys.argv[1]))
g = json.loads(json.dumps(c)); q = g["blocks"][0]["gram"]
q[0][1] = q[1][0] = str(Fraction(q[0][1]) + Fraction(1, 1000))
json.dump(g, open(sys.argv[2], "w"))
w = json.loads(json.dumps(c)); w["c"][0] = w["c"][0].replace("x1", "x1*(1+1/1000)", 1)
json.dump(w, open(sys.argv[3], "w"))
PY
for w in wrong_gram wrong_c; do
  "$tfgen" sos --certificate "$tmp/$w.json" >"$tmp/$w.txt" 2>&1; rc=$?
  if [ $rc -eq 0 ]; then bad "$w accepted"; else [ $rc -eq 3 ] && grep -q "^tfgen: not established: certificate rejected" "$tmp/$w.txt" && ok "$w rejected: $(cut -c1-90 "$tmp/$w.txt")" || bad "$w"; fi
done
# The thesis's printed controller: x2^2 coefficient of G is -14 k2 - 8 < 0 for k2 = -0.57 > -4/7.
"$tfgen" sos "$src/examples/convex/ex6_4.json" --check "u=-1.22*x1 - 0.57*x2 - 0.129*x2^3" >"$tmp/chk.txt"; rc=$?
if [ $rc -eq 1 ] && grep -q "^counterexample: x1=.*G=-" "$tmp/chk.txt"; then ok "thesis controller: $(cat "$tmp/chk.txt")"; else bad "check thesis rc=$rc $(cat "$tmp/chk.txt")"; fi
u=$($py -c "import json;print(json.load(open('$cert'))['c'][0])")
"$tfgen" sos "$src/examples/convex/ex6_4.json" --check "u=$u" >"$tmp/chk2.txt"; rc=$?
if [ $rc -eq 0 ] && grep -q "^certified" "$tmp/chk2.txt"; then ok "emitted controller --check certified"; else bad "check emitted rc=$rc $(cat "$tmp/chk2.txt")"; fi

# --- Example 7.3: Putinar multipliers (7.7), p in [0.7, 1.3] ---
e73="$src/examples/convex/ex7_3.json"
if "$tfgen" sos "$e73" --out "$tmp/e73" >"$tmp/e73.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/e73.txt" \
   && grep -q "^proved: G >= 0 for all x and p in \[7/10, 13/10\]$" "$tmp/e73.txt"; then ok "sos ex7_3 exact, p in [7/10, 13/10]"; else bad "sos ex7_3: $(cat "$tmp/e73.txt")"; fi
c73="$tmp/e73/ex7_3.certificate.json"
"$tfgen" sos "$e73" --out "$tmp/e73b" >/dev/null 2>&1
for f in ex7_3.hpp ex7_3.json ex7_3.certificate.json; do cmp -s "$tmp/e73/$f" "$tmp/e73b/$f" || bad "ex7_3: $f differs between runs"; done
# The certificate's shape (spec 6) and its identity and PSD blocks re-checked by SymPy, not GiNaC.
$py - "$c73" <<'PY' && ok "ex7_3 certificate: blocks 1, p - 7/10, 13/10 - p; x1*p, x2*p pruned; identity and PSD in SymPy" || bad "ex7_3 certificate (SymPy)"
import json, sys, sympy as sp
c = json.load(open(sys.argv[1]))
assert [b["weight"] for b in c["blocks"]] == ["1", "p - 7/10", "13/10 - p"], [b["weight"] for b in c["blocks"]]
m = json.load(open(sys.argv[1].replace(".certificate.json", ".json")))["certificate"]
assert m["certified"] == "exact" and m["proved"] == "G >= 0 for all x and p in [7/10, 13/10]" and m["multipliers"] == {"degree": 2, "count": 2}, m
assert c["blocks"][0]["basis"] == ["x1", "x2", "x1^2", "x1*x2", "x2^2"], c["blocks"][0]["basis"]
assert [b["basis"] for b in c["blocks"][1:]] == [["x1", "x2"], ["x1", "x2"]]
pr = {(q["monomial"], q["why"]) for q in c["pruned"]}
assert {("x1*p", "Newton polytope"), ("x2*p", "Newton polytope")} <= pr, pr
x1, x2, p = sp.symbols("x1 x2 p"); x = [x1, x2]; S = lambda e: sp.sympify(e.replace("^", "**"), locals={"x1": x1, "x2": x2, "p": p})
a, b, al = S(c["a"]), S(c["b"]), sp.Rational(c["alpha"])
F = [S(c["f"][i]) * a + S(c["g"][i][0]) * S(c["c"][0]) for i in range(2)]
G = b * sum(sp.diff(F[i], x[i]) for i in range(2)) - al * sum(sp.diff(b, x[i]) * F[i] for i in range(2))
for blk in c["blocks"]:
    z = sp.Matrix([S(m) for m in blk["basis"]]); Q = sp.Matrix([[sp.Rational(v) for v in r] for r in blk["gram"]])
    assert Q == Q.T and Q.is_positive_semidefinite, blk["weight"]
    G -= S(blk["weight"]) * (z.T * Q * z)[0]
assert sp.expand(G) == 0, sp.expand(G)
PY
if "$tfgen" sos --certificate "$c73" >"$tmp/c73.txt" && grep -q "p in \[7/10, 13/10\]" "$tmp/c73.txt"; then ok "ex7_3 certificate re-checked: $(cut -c1-40 "$tmp/c73.txt")..."; else bad "ex7_3 certificate: $(cat "$tmp/c73.txt")"; fi
$py - "$c73" "$tmp" <<'PY'
import json, sys
from fractions import Fraction
c = json.load(open(sys.argv[1])); d = sys.argv[2]
def out(name, f):
    w = json.loads(json.dumps(c)); f(w); json.dump(w, open(f"{d}/{name}.json", "w"))
def s1(w): q = w["blocks"][1]["gram"]; q[0][1] = q[1][0] = str(Fraction(q[0][1]) + Fraction(1, 1000))
def state_weight(w): w["blocks"][1]["weight"] = "x1^2*(p - 7/10)"
def drop(w): del w["blocks"][2]
def dup(w): w["parameters"] = ["p", "x2"]   # x2 would parse as a constant: d/dx2 lost
out("wrong_s1", s1); out("wrong_weight", state_weight); out("wrong_drop", drop); out("wrong_dup", dup)
PY
# rejected (not established, exit 3); a name used twice is a malformed certificate (bad input, exit 2)
for w in "wrong_s1:3:rejected: the identity" "wrong_weight:3:rejected: weight .* neither a positive constant" "wrong_drop:3:rejected: the identity" \
         "wrong_dup:2:error: --certificate: .*parameters: a name is used twice"; do
  f=${w%%:*}; why=${w#*:}; want=${why%%:*}; why=${why#*:}
  "$tfgen" sos --certificate "$tmp/$f.json" >"$tmp/$f.txt" 2>&1; rc=$?
  if [ $rc -eq 0 ]; then bad "$f accepted"; else [ $rc -eq "$want" ] && grep -q "^tfgen: .*$why" "$tmp/$f.txt" && ok "$f rejected: $(cut -c1-90 "$tmp/$f.txt")" || bad "$f: $(cat "$tmp/$f.txt")"; fi
done
# multipliers.degree 4: s_j on x1..x2^2 (5x5 blocks); a larger feasible set, so the l1 optimum cannot grow
sed 's/"multipliers": {"degree": 2}/"multipliers": {"degree": 4}/' "$e73" >"$tmp/e73d4.json"
if "$tfgen" sos "$tmp/e73d4.json" --out "$tmp/e73d4" >"$tmp/e73d4.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/e73d4.txt" \
   && $py - "$tmp/e73d4/ex7_3.json" "$tmp/e73/ex7_3.json" "$tmp/e73d4/ex7_3.certificate.json" >"$tmp/d4.txt" <<'PY'
import json, sys
l4, l2 = (json.load(open(f))["certificate"]["l1_optimum"] for f in sys.argv[1:3])
c = json.load(open(sys.argv[3]))
assert [b["basis"] for b in c["blocks"][1:]] == [["x1", "x2", "x1^2", "x1*x2", "x2^2"]] * 2
assert l4 <= l2 * (1 + 1e-6), (l4, l2)
print(f"l1 {l4:.6g} <= {l2:.6g}")
PY
then ok "ex7_3 multipliers.degree 4 exact, $(cat "$tmp/d4.txt")"; else bad "ex7_3 degree 4: $(tail -3 "$tmp/e73d4.txt")"; fi
u73=$($py -c "import json;print(json.load(open('$c73'))['c'][0])")
"$tfgen" sos "$e73" --check "u=$u73" >"$tmp/chk73.txt"; rc=$?
if [ $rc -eq 0 ] && grep -q "^certified" "$tmp/chk73.txt"; then ok "emitted ex7_3 controller --check certified"; else bad "check emitted ex7_3 rc=$rc $(cat "$tmp/chk73.txt")"; fi
# Spec 3.3 on pruning, outside tfgen (SymPy + cvxopt): with x1*p, x2*p in z the best Gram margin is 0, without them positive.
if $py "$src/tests/convex_prune73.py" "$u73" >"$tmp/prune.json" && $py -c "import json,sys;m=json.load(open('$tmp/prune.json'));sys.exit(0 if m['with_p'] <= 1e-7 and m['without_p'] > 0.01 else 1)"; then
  ok "ex7_3 Gram margin with x1*p, x2*p / without (cvxopt): $(cat "$tmp/prune.json")"; else bad "ex7_3 pruning evidence: $(cat "$tmp/prune.json")"; fi
# The thesis's printed Example 7.3 controller (docs/convex.md says what this means).
"$tfgen" sos "$e73" --check "u=-1.3446*x1 - 0.9005*x2 - 0.0902*x2^3" >"$tmp/chkt73.txt"; rc=$?
# Result: a counterexample. The quartic part of G does not depend on p and is negative along x = t(-1, 2)
# (-4073/1250 t^4) for k3 = -0.0902: G -> -inf there for every p. The printed point is re-evaluated in SymPy.
if [ $rc -eq 1 ] && grep -q "^counterexample: x1=.*, x2=.*, p=.*, G=-" "$tmp/chkt73.txt"; then ok "thesis 7.3 controller: $(cat "$tmp/chkt73.txt")"; else bad "check thesis 7.3 rc=$rc $(cat "$tmp/chkt73.txt")"; fi
$py - "$tmp/chkt73.txt" <<'PY' && ok "thesis 7.3: G at the point < 0 (SymPy), quartic part -4073/1250 at (-1, 2)" || bad "thesis 7.3 counterexample not confirmed by SymPy"
import re, sys, sympy as sp
txt = open(sys.argv[1]).read()
x1, x2, p = sp.symbols("x1 x2 p")
c = sp.Rational("-1.3446") * x1 + sp.Rational("-0.9005") * x2 + sp.Rational("-0.0902") * x2**3
b = 3*x1**2 + 2*x1*x2 + 2*x2**2; F = [p*x2 - x1**3 + x1**2, c]; X = [x1, x2]
G = sp.expand(b * sum(sp.diff(F[i], X[i]) for i in range(2)) - 4 * sum(sp.diff(b, X[i]) * F[i] for i in range(2)))
exact = sp.Rational(re.search(r"exactly (-?[0-9/]+)", txt).group(1))
pt = {s: sp.Rational(v) for s, v in re.findall(r"(x1|x2|p)=(-?[0-9.e+-]+)", txt)}
v = G.subs({x1: pt["x1"], x2: pt["x2"], p: pt["p"]})
assert sp.Rational(7, 10) <= pt["p"] <= sp.Rational(13, 10) and v == exact and v < 0, (pt, v, exact)
quartic = sum(t for t in G.as_ordered_terms() if sp.Poly(t, x1, x2).total_degree() == 4)
assert not quartic.has(p) and quartic.subs({x1: -1, x2: 2}) == sp.Rational(-4073, 1250)
PY

# --- Examples 6.2, 6.3: tfgen analyze, div(rho f) compared in GiNaC (normal of the difference) ---
if g++ -std=c++17 -O0 "$src/tests/convex_expr_eq.cpp" $(pkg-config --cflags --libs ginac) -o "$tmp/expr_eq" 2>"$tmp/cc.txt"; then
  for e in "6_2|4*(x1^2+x2^2)^(-2)" "6_3|16*x2^2*(x1^2+x2^2)^(-3)"; do
    ex=${e%%|*}; want=${e#*|}
    "$tfgen" analyze "$src/examples/convex/ex$ex.json" --format json >"$tmp/an$ex.json"; rc=$?
    for key in divergence divergence_reduced; do
      got=$($py -c "import json;print(json.load(open('$tmp/an$ex.json'))['$key'])" 2>/dev/null)
      if [ $rc -eq 0 ] && "$tmp/expr_eq" "$got" "$want" x1 x2 >"$tmp/eq.txt"; then ok "ex$ex $key = $got = $want"; else bad "ex$ex $key rc=$rc '$got' vs $want: $(cat "$tmp/eq.txt")"; fi
    done
    $py -c "import json,sys;j=json.load(open('$tmp/an$ex.json'));sys.exit(0 if j['P_nonnegative']=='exact' and j['integrability']['holds'] else 1)" && ok "ex$ex P >= 0 exact, integrable" || bad "ex$ex certificate"
  done
  # Example 6.2 with the thesis's general alpha (|x|^-6, b^3): div = |x|^-6 ((4 - 6) x1 + 8), sign-indefinite
  sed 's/"alpha": 2/"alpha": 3/' "$src/examples/convex/ex6_2.json" >"$tmp/a3.json"
  "$tfgen" analyze "$tmp/a3.json" --format json >"$tmp/a3out.json"; rc=$?
  got=$($py -c "import json;print(json.load(open('$tmp/a3out.json'))['divergence'])" 2>/dev/null)
  if [ $rc -eq 1 ] && "$tmp/expr_eq" "$got" "(8 - 2*x1)*(x1^2+x2^2)^(-3)" x1 x2 >/dev/null && grep -q '"P_nonnegative": "none"' "$tmp/a3out.json"; then ok "ex6_2, alpha 3: div = (8 - 2 x1)|x|^-6, P >= 0 not certified, refuted by a point (rc=1)"; else bad "ex6_2 alpha 3: rc=$rc $got"; fi
  # the comparison can fail: 6.2's divergence is not 6.3's
  if "$tmp/expr_eq" "$($py -c "import json;print(json.load(open('$tmp/an6_2.json'))['divergence'])")" "16*x2^2*(x1^2+x2^2)^(-3)" x1 x2 >/dev/null; then bad "expr_eq accepts a wrong divergence"; else ok "expr_eq rejects 6.2 against 6.3's divergence"; fi
  "$tfgen" analyze "$src/examples/convex/ex6_2.json" | grep -q "^P factored = 4\*(x2^2 + x1^2)$" && ok "ex6_2 P factored = 4*(x2^2 + x1^2)" || bad "ex6_2 factored"
  "$tfgen" analyze "$src/examples/convex/ex6_3.json" >"$tmp/an.txt" && grep -q "^P factored = 16\*x2^2$" "$tmp/an.txt" && ok "ex6_3 text: $(grep '^div' "$tmp/an.txt" | tail -1)" || bad "ex6_3 text: $(cat "$tmp/an.txt")"
else bad "convex_expr_eq.cpp: $(head -3 "$tmp/cc.txt")"; fi

# --- emitted headers: strict compile, eval against GiNaC; deterministic bytes ---
"$tfgen" sos "$src/examples/convex/ex6_4.json" --out "$tmp/s2" >/dev/null 2>&1
cmp -s "$tmp/s/ex6_4.hpp" "$tmp/s2/ex6_4.hpp" && cmp -s "$tmp/s/ex6_4.json" "$tmp/s2/ex6_4.json" && cmp -s "$cert" "$tmp/s2/ex6_4.certificate.json" && ok "deterministic bytes" || bad "bytes differ between runs"
compile_eval() {  # header ns n expr states...
  local h=$1 ns=$2 n=$3 e=$4; shift 4
  if g++ -std=c++17 -Wall -Wextra -Werror -DCONVEX_HEADER="\"$h\"" -DCONVEX_NS=$ns -DCONVEX_N=$n "$src/tests/convex_eval.cpp" \
       $(pkg-config --cflags --libs ginac) -o "$tmp/eval_$ns" 2>"$tmp/cc.txt" && "$tmp/eval_$ns" "$e" "$@" >"$tmp/ev.txt"; then
    ok "$ns.hpp compiles strictly, $(cat "$tmp/ev.txt")"; else bad "$ns.hpp: $(cat "$tmp/cc.txt" "$tmp/ev.txt" 2>/dev/null | head -5)"; fi
}
compile_eval "$tmp/s/ex6_4.hpp" ex6_4 2 "$u" x1 x2
ku=$($py -c "import json;k=json.load(open('$tmp/p/pendulum.json'))['controller']['K_exact'][0];print('+'.join(f'({v})*x{i+1}' for i,v in enumerate(k)))")
compile_eval "$tmp/p/pendulum.hpp" pendulum 4 "$ku" x1 x2 x3 x4
compile_eval "$tmp/e73/ex7_3.hpp" ex7_3 2 "$u73" x1 x2

# --- a rational system (6.31): f = f~/h, g = g~/h with h = 1 + x1^2 ---
if "$tfgen" sos "$src/examples/convex/rational.json" --out "$tmp/rat" >"$tmp/rat.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/rat.txt"; then ok "sos rational exact"; else bad "sos rational: $(tail -3 "$tmp/rat.txt")"; fi
# Independently of tfgen's (6.31): div(rho (f + g u)) computed in SymPy from rho = a/b^alpha,
# f = f~/h, g = g~/h, u = c/a equals (sum of the certificate's blocks) / (b^(alpha+1) h^2).
$py - "$tmp/rat/rational.certificate.json" <<'PY' && ok "rational: div(rho(f+gu)) = G/(b^(alpha+1) h^2), G = the certificate's SOS (SymPy)" || bad "rational: SymPy check of (6.31)"
import json, sys, sympy as sp
c = json.load(open(sys.argv[1]))
xs = sp.symbols(c["states"]); env = {str(v): v for v in xs}
P = lambda s: sp.sympify(s, locals=env)
b, h, a, alpha = P(c["b"]), P(c["h"]), P(c["a"]), sp.Rational(c["alpha"])
u = [P(ck) / a for ck in c["c"]]
rho = a / b**alpha
F = [(P(c["f"][i]) + sum(P(c["g"][i][k]) * u[k] for k in range(len(u)))) / h for i in range(len(xs))]
div = sum(sp.diff(rho * F[i], xs[i]) for i in range(len(xs)))
G = 0
for blk in c["blocks"]:
    z = sp.Matrix([P(m) for m in blk["basis"]]); Q = sp.Matrix([[sp.Rational(q) for q in row] for row in blk["gram"]])
    G += P(blk["weight"]) * (z.T * Q * z)[0, 0]
sys.exit(0 if sp.simplify(div - G / (b**(alpha + 1) * h**2)) == 0 else 1)
PY
$py - "$src/examples/convex/rational.json" "$tmp/ex6_4h.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["h"] = "1 - x1^2"; json.dump(d, open(sys.argv[2], "w"))
PY
"$tfgen" sos "$tmp/ex6_4h.json" --out "$tmp/ratbad" >"$tmp/ratbad.txt" 2>&1; rc=$?
if [ $rc -eq 2 ] && grep -q "^tfgen: error: .*h: positivity is proved only" "$tmp/ratbad.txt" && [ ! -e "$tmp/ratbad" ]; then ok "h = 1 - x1^2 refused"; else bad "h not positive: rc=$rc $(cat "$tmp/ratbad.txt")"; fi

# --- the feasibility objective: every coefficient free, an interior point, certified ---
$py - "$src/examples/convex/ex6_4.json" "$tmp/ex6_4f.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["name"] = "ex6_4f"; d["density"]["objective"] = "feasibility"
json.dump(d, open(sys.argv[2], "w"))
PY
if "$tfgen" sos "$tmp/ex6_4f.json" --out "$tmp/f64" >"$tmp/f64.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/f64.txt"; then ok "sos feasibility exact"; else bad "sos feasibility: $(tail -3 "$tmp/f64.txt")"; fi
$py - "$tmp/f64.txt" "$tmp/sos.txt" <<'PY' && ok "feasibility: a margin 10x the l1 controller's, more terms" || bad "feasibility margin"
import re, sys
margin = lambda t: float(re.search(r"rounded controller ([0-9.e+-]+)", t).group(1))
terms = lambda t: re.search(r"^u = (.*)  \(emitted", t, re.M).group(1).count("*x")
f, l = open(sys.argv[1]).read(), open(sys.argv[2]).read()
sys.exit(0 if margin(f) > 10 * margin(l) and terms(f) > terms(l) else 1)
PY

# --- Example 6.5 (rigid body, 6 states, 3 inputs): a certified controller ---
if "$tfgen" sos "$src/examples/convex/ex6_5.json" --out "$tmp/r" >"$tmp/r.txt" 2>&1 && grep -q "^certificate: exact" "$tmp/r.txt"; then ok "sos ex6_5 exact"; else bad "sos ex6_5: $(tail -3 "$tmp/r.txt")"; fi
if "$tfgen" sos --certificate "$tmp/r/ex6_5.certificate.json" >/dev/null; then ok "ex6_5 certificate re-checked"; else bad "ex6_5 certificate rejected"; fi
$py - "$tmp/r/ex6_5.json" <<'PY' && ok "ex6_5: three inputs, each with a nonzero linear part, certified exact" || bad "ex6_5 manifest"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["certificate"]["certified"] == "exact"
co = m["controller"]["coefficients"]
for u, w, p in (("u1", "w1", "psi1"), ("u2", "w2", "psi2"), ("u3", "w3", "psi3")):
    lin = {e["monomial"]: e["printed"] for e in co if e["input"] == u}
    assert lin.get(w, 0) < 0 and lin.get(p, 0) < 0, (u, lin)   # damping and restoring terms on each axis
PY
# The thesis's printed (6.28)-(6.30), with b (6.27) and alpha = 6: G < 0 at a point (docs/convex.md).
u65="u1=-0.49*psi1^3 - 0.86*w1^3 - 1.2*w1*psi1^2 - 1.5*w1*psi2^2 - 1.1*w1*psi3^2 + 0.37*w1^2*psi1 - 2.6*w1 - 0.77*psi1 + 0.035*w2*psi1*psi2"
u65+=";u2=-0.28*psi2^3 - 0.29*w2^3 - 0.27*w2*psi1^2 + 0.17*w2^2 - 0.37*psi1^2*psi2 - 0.69*w2*psi2^2 - 1.1*w2*psi3^2 - 0.45*psi2*psi3^2 - 1.1*w1^2*w2 - 0.44*w1*psi1*psi2 - 0.46*psi2 - 1.1*w2 + 0.24*w1*w2*psi1"
u65+=";u3=-0.14*psi3^3 - 0.18*w3^3 - 0.44*w1^2*w3 - 0.34*w2^2*w3 - 0.55*w3*psi2^2 + 0.11*w1^2*psi3 + 0.052*w3^2*psi3 - 0.18*psi1^2*psi3 - 0.039*psi2^2*psi3 - 0.2*w2^2*psi3 - 0.38*w3*psi3^2 + 0.4*w2*w3*psi2 + 0.37*w1*w3*psi1 + 0.43*w2*psi2*psi3 - 0.69*w3 - 0.35*psi3"
"$tfgen" sos "$src/examples/convex/ex6_5.json" --check "$u65" >"$tmp/c65.txt" 2>&1; rc=$?
if [ $rc -eq 1 ] && grep -q "^counterexample: w1=.*G=-" "$tmp/c65.txt"; then ok "thesis (6.28)-(6.30): counterexample"; else bad "thesis 6.5 check: rc=$rc $(tail -2 "$tmp/c65.txt")"; fi

# --- bad input: exit 2, one line naming the key, nothing written ---
expect() {  # expect rc pattern json-text [extra args]
  local want=$1 pattern=$2 text=$3 cmd=${4:-sos}; local f="$tmp/bad.json" out="$tmp/badout"; rm -rf "$out"
  printf '%s' "$text" >"$f"
  if [ "$cmd" = analyze ]; then "$tfgen" analyze "$f" >"$tmp/o" 2>"$tmp/e"; else "$tfgen" $cmd "$f" --out "$out" >"$tmp/o" 2>"$tmp/e"; fi; local rc=$?
  if [ $rc -eq "$want" ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -qE -- "$pattern" "$tmp/e" && [ ! -e "$out" ]; then ok "rc=$rc $(cat "$tmp/e")"
  else bad "want rc=$want /$pattern/, got rc=$rc: $(cat "$tmp/e")"; fi
}
D='"density": {"b": "3*x1^2 + 2*x1*x2 + 2*x2^2", "alpha": 4, "c": {"degrees": [1, 2, 3]}}'
H='"name": "t", "states": ["x1", "x2"], "inputs": ["u"], "g": [["0"], ["1"]]'
expect 2 "colour: unknown key" "{$H, \"f\": [\"x2\", \"0\"], \"colour\": 1, $D}"
expect 2 "name 'x1' is used twice" "{\"name\": \"t\", \"states\": [\"x1\", \"x2\"], \"inputs\": [\"x1\"], \"g\": [[\"0\"], [\"1\"]], \"f\": [\"x2\", \"0\"], $D}"
expect 2 "f\[0\]: undeclared symbol 'y' in 'x2 \+ y'" "{$H, \"f\": [\"x2 + y\", \"0\"], $D}"
expect 2 "f: must be a list of 2" "{$H, \"f\": [\"x2\"], $D}"
expect 2 "f\[0\]: must be a polynomial" "{$H, \"f\": [\"sin(x1) + x2\", \"0\"], $D}"
expect 2 "f\[1\]: f\(0, p\) must be 0" "{$H, \"f\": [\"x2\", \"1 + x1\"], $D}"
expect 2 "density.b: is not positive definite" "{$H, \"f\": [\"x2\", \"0\"], \"density\": {\"b\": \"x1^2 - x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1]}}}"
expect 2 "density.alpha: 1 fails the integrability .* smallest integer alpha that passes is 3" "{$H, \"f\": [\"x2 - x1^3 + x1^2\", \"0\"], \"density\": {\"b\": \"3*x1^2 + 2*x1*x2 + 2*x2^2\", \"alpha\": 1, \"c\": {\"degrees\": [1, 2, 3]}}}"
expect 2 "not valid JSON" "{$H,"
expect 3 "CSDP reported the SOS program of the l1 synthesis infeasible \(no exact infeasibility certificate" "{$H, \"f\": [\"x1\", \"0\"], \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1]}}}"
expect 2 "lmi.A: must be 2 rows" "{$H, \"f\": [\"x2\", \"0\"], \"lmi\": {\"A\": [[0, 1]], \"B\": [[0], [1]]}}" lmi
P73='"parameters": {"p": [0.7, 1.3]}, "f": ["p*x2 - x1^3 + x1^2", "0"]'
expect 2 "parameters.p: lo must be below hi" "{$H, \"parameters\": {\"p\": [1.3, 0.7]}, \"f\": [\"p*x2 - x1^3 + x1^2\", \"0\"], $D}"
expect 2 "density.b: must not depend on the parameter p" "{$H, $P73, \"density\": {\"b\": \"3*x1^2 + 2*x1*x2 + 2*p*x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1, 2, 3]}}}"
# q*x1^2 in f puts q*x1^3 in G: no square (x1*q is outside the Newton polytope) and no s_j(x) c_j(q) with s_j quadratic makes it
expect 3 "CSDP reported the SOS program of the l1 synthesis infeasible.*21 constraints" "{$H, \"parameters\": {\"p\": [0.7, 1.3], \"q\": [-1, 1.1]}, \"f\": [\"p*x2 - x1^3 + q*x1^2\", \"0\"], $D}"
expect 2 "density.multipliers: must be .* d even" "{$H, $P73, \"density\": {\"b\": \"3*x1^2 + 2*x1*x2 + 2*x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1, 2, 3]}, \"multipliers\": {\"degree\": 3}}}"
"$tfgen" sos "$e73" --check "u=-p*x1" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -q -- "--check: undeclared symbol 'p' in '-p\*x1'" "$tmp/e" && ok "rc=2 $(cat "$tmp/e")" || bad "--check with p: rc=$rc $(cat "$tmp/e")"
A='"name": "t", "states": ["x1", "x2"], "f": ["-2*x1 + x1^2 - x2^2", "-2*x2 + 2*x1*x2"]'
expect 2 "inputs: tfgen analyze takes a closed system" "{$H, \"f\": [\"x2\", \"0\"], \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 2, \"a\": \"1\", \"c\": {\"degrees\": [1]}}}" analyze
expect 2 "density.a: tfgen analyze needs" "{$A, \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 2}}" analyze
expect 2 "density.b: is not positive definite" "{$A, \"density\": {\"b\": \"x1^2 - x2^2\", \"alpha\": 2, \"a\": \"1\"}}" analyze
expect 2 "density.c: the system has no inputs" "{$A, \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 2, \"a\": \"1\", \"c\": {\"degrees\": [1]}}}" analyze
expect 2 "inputs: missing" "{$A, \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 2, \"a\": \"1\"}}"
expect 2 "density.a: tfgen sos synthesises a" "{$H, \"f\": [\"x2\", \"0\"], \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 4, \"a\": \"1\", \"c\": {\"degrees\": [1]}}}"
echo "$fails failure(s)"
[ $fails -eq 0 ]
