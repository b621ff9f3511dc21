#!/usr/bin/env bash
# The solver layer of tfgen lmi / sos (docs/convex.md "Solver"): retries of
# the synthesis before "not established", the scaled LMI, negative verdicts
# without "exists", the time limit, the coefficient rule, the degenerate
# program, and the scratch directories removed on a signal.
set -u
tfgen=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TMPDIR="$tmp/tmpdir"; mkdir -p "$TMPDIR"   # private: tfgen-csdp-* left behind are seen
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
left() { ls -d "$TMPDIR"/tfgen-csdp-* 2>/dev/null | wc -l; }
ex64="$src/examples/convex/ex6_4.json"

# --- Example 6.4, alpha = 6, c of degrees 1..8: the interior re-solve on the l1
# support is not solved; the retries end in an exactly certified controller ---
sed 's/"alpha": 4/"alpha": 6/; s/"degrees": \[1, 2, 3\]/"degrees": [1, 2, 3, 4, 5, 6, 7, 8]/' "$ex64" >"$tmp/d8.json"
"$tfgen" sos "$tmp/d8.json" --out "$tmp/d8" >"$tmp/d8.txt" 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "^retried after: CSDP reported the SOS program of the interior re-solve" "$tmp/d8.txt" \
   && grep -q "^controller: from " "$tmp/d8.txt" && grep -q "^certificate: exact" "$tmp/d8.txt" \
   && "$tfgen" sos --certificate "$tmp/d8/ex6_4.certificate.json" >/dev/null; then ok "degrees 1..8, alpha 6: retried, certified exactly"
else bad "degrees 1..8: rc=$rc $(grep -v '^G\|^l1' "$tmp/d8.txt" | tail -4)"; fi
if grep -qi "exists" "$tmp/d8.txt"; then bad "degrees 1..8: 'exists' in the output"; else ok "degrees 1..8: no 'exists'"; fi
sed 's/"alpha": 4/"alpha": 6/; s/"degrees": \[1, 2, 3\]/"degrees": [1, 2, 3, 4, 5, 6, 7, 8, 9]/' "$ex64" >"$tmp/d9.json"
"$tfgen" sos "$tmp/d9.json" --out "$tmp/d9" >"$tmp/d9.txt" 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "^certificate: exact" "$tmp/d9.txt"; then ok "degrees 1..9, alpha 6: certified exactly"
elif [ $rc -eq 3 ] && grep -q "not established: no exactly certified controller found" "$tmp/d9.txt"; then ok "degrees 1..9: not established (exit 3)"
else bad "degrees 1..9: rc=$rc $(tail -2 "$tmp/d9.txt")"; fi

sed 's/"alpha": 4/"alpha": 7/; s/"degrees": \[1, 2, 3\]/"degrees": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]/' "$ex64" >"$tmp/d12.json"
"$tfgen" sos "$tmp/d12.json" --out "$tmp/d12" >"$tmp/d12.txt" 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "^controller: from .*c of degree at most" "$tmp/d12.txt" && grep -q "^certificate: exact" "$tmp/d12.txt" \
   && "$tfgen" sos --certificate "$tmp/d12/ex6_4.certificate.json" >/dev/null; then ok "degrees 1..12, alpha 7: retried at lower degrees, certified exactly"
else bad "degrees 1..12: rc=$rc $(grep -v '^G\|^l1\|^retried' "$tmp/d12.txt" | tail -4)"; fi

# --- LMI: the feasibility solve with decay 20 on the pendulum (scaled and re-centred), and decay 200 (||K|| ~ 1e7: the double eigenvalue
# checks miss by rounding, the exact LDL^T certifies), checked exactly here: Routh-Hurwitz on
# det(sI - (A + BK + lam I)) in rationals, A and B the exact Jacobians ---
for lam in 20 200; do
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --objective feasibility --decay $lam --out "$tmp/l$lam" >"$tmp/l$lam.txt" 2>&1 && grep -q "exact LDL^T: holds" "$tmp/l$lam.txt"
then ok "lmi pendulum --decay $lam: certified, exit 0"; else bad "lmi decay $lam: $(tail -2 "$tmp/l$lam.txt")"; fi
$py - "$tmp/l$lam/pendulum.json" $lam <<'PY' && ok "decay $lam: every pole of A+BK left of -$lam (exact Routh-Hurwitz)" || bad "decay $lam: exact pole check"
import json, sys
from fractions import Fraction as F
d = F(7, 100) - F(1, 400)                        # 7/100 - cos(0)^2/400
A = [[0, 1, 0, 0], [0, 0, -F(981, 40000) / d, 0], [0, 0, 0, 1], [0, 0, F(20601, 20000) / d, 0]]
B = [0, F(1, 30) / d, 0, -F(1, 20) / d]
lam = F(sys.argv[2])
K = [F(v) for v in json.load(open(sys.argv[1]))["controller"]["K_exact"][0]]
n = 4
M = [[F(A[i][j]) + B[i] * K[j] + (lam if i == j else 0) for j in range(n)] for i in range(n)]
def charpoly(M):  # Faddeev-LeVerrier: s^n + c1 s^(n-1) + ... + cn
    n = len(M); c = [F(1)]; Mk = [[F(0)] * n for _ in range(n)]
    for k in range(1, n + 1):
        Mk = [[sum(M[i][l] * Mk[l][j] for l in range(n)) + (c[-1] if i == j else 0) for j in range(n)] for i in range(n)]
        AM = [[sum(M[i][l] * Mk[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
        c.append(-sum(AM[i][i] for i in range(n)) / k)
    return c
def hurwitz(c):  # Routh array: every first-column entry > 0
    rows = [c[0::2], c[1::2]]
    while len(rows[-1]) > 0 and any(rows[-1]):
        a, b = rows[-2], rows[-1]
        if b[0] <= 0: return False
        nxt = [(b[0] * (a[i + 1] if i + 1 < len(a) else 0) - a[0] * (b[i + 1] if i + 1 < len(b) else 0)) / b[0] for i in range(max(len(a), len(b)) - 1)]
        rows.append([v for v in nxt][:max(len(a) - 1, 0)])
    first = [r[0] for r in rows if r]
    return len(first) == n + 1 and all(v > 0 for v in first)
sys.exit(0 if hurwitz(charpoly(M)) else 1)
PY
done

# --- Negative verdicts: not established (exit 3), never "exists" ---
"$tfgen" lmi "$src/examples/convex/pendulum.json" --gain-bound 1 --out "$tmp/g1" >"$tmp/g1.txt" 2>"$tmp/g1e"; rc=$?
if [ $rc -eq 3 ] && [ "$(wc -l <"$tmp/g1e")" -eq 1 ] && grep -q "^tfgen: not established: lmi: no state feedback with decay rate 0 and ||K|| <= 1 found" "$tmp/g1e" \
   && ! grep -q "exists (" "$tmp/g1e" && [ ! -e "$tmp/g1" ]; then ok "lmi --gain-bound 1: not established, exit 3"; else bad "gain bound 1: rc=$rc $(cat "$tmp/g1e")"; fi
H='"name": "t", "states": ["x1", "x2"], "inputs": ["u"], "g": [["0"], ["1"]]'
printf '%s' "{$H, \"f\": [\"x1\", \"0\"], \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1]}}}" >"$tmp/inf.json"
"$tfgen" sos "$tmp/inf.json" --out "$tmp/inf" >"$tmp/inf.txt" 2>"$tmp/infe"; rc=$?
if [ $rc -eq 3 ] && [ "$(wc -l <"$tmp/infe")" -eq 1 ] && grep -q "CSDP reported the SOS program of the l1 synthesis infeasible (no exact infeasibility certificate" "$tmp/infe" \
   && ! grep -qi "exists" "$tmp/infe" && [ ! -e "$tmp/inf" ]; then ok "sos infeasible: not established, exit 3"; else bad "sos infeasible: rc=$rc $(cat "$tmp/infe")"; fi

# --- The degenerate program (G = 0: no constraints): handled, no "CSDP exited" ---
printf '%s' "{\"name\": \"z\", \"states\": [\"x1\", \"x2\"], \"inputs\": [\"u\"], \"f\": [\"0\", \"0\"], \"g\": [[\"0\"], [\"0\"]], \"density\": {\"b\": \"x1^2 + x2^2\", \"alpha\": 4, \"c\": {\"degrees\": [1]}}}" >"$tmp/zero.json"
"$tfgen" sos "$tmp/zero.json" --out "$tmp/zero" >"$tmp/zero.txt" 2>"$tmp/zeroe"; rc=$?
if [ $rc -eq 3 ] && [ "$(wc -l <"$tmp/zeroe")" -eq 1 ] && ! grep -q "CSDP exited\|exited with code" "$tmp/zero.txt" "$tmp/zeroe"; then ok "G = 0: not established, exit 3 ($(cat "$tmp/zeroe"))"
else bad "G = 0: rc=$rc $(cat "$tmp/zeroe")"; fi

# --- The time limit: --solver-seconds, on the clock, not established naming it ---
ex65="$src/examples/convex/ex6_5.json"
start=$(date +%s.%N)
"$tfgen" sos "$ex65" --solver-seconds 0.05 --out "$tmp/tl" >"$tmp/tl.txt" 2>"$tmp/tle"; rc=$?
el=$(echo "$(date +%s.%N) - $start" | bc)
if [ $rc -eq 3 ] && grep -q "time limit (--solver-seconds 0.05)" "$tmp/tle" && [ "$(wc -l <"$tmp/tle")" -eq 1 ] && [ ! -e "$tmp/tl" ] && [ "$(left)" -eq 0 ]
then ok "sos --solver-seconds 0.05: not established in ${el}s"; else bad "sos time limit: rc=$rc $(cat "$tmp/tle")"; fi
"$tfgen" sos "$ex64" --solver-seconds 0.0001 --check "u=-x1-x2" >"$tmp/tc.txt" 2>"$tmp/tce"; rc=$?
if [ $rc -eq 3 ] && grep -q "time limit (--solver-seconds 0.0001)" "$tmp/tce" && [ "$(left)" -eq 0 ]; then ok "--check --solver-seconds: not established"; else bad "--check time limit: rc=$rc $(cat "$tmp/tce")"; fi
"$tfgen" lmi "$src/examples/convex/pendulum.json" --solver-seconds 0.000001 --out "$tmp/tlm" >"$tmp/tlm.txt" 2>"$tmp/tlme"; rc=$?
if [ $rc -eq 3 ] && grep -q "time limit (--solver-seconds 1e-06)" "$tmp/tlme" && [ ! -e "$tmp/tlm" ]; then ok "lmi --solver-seconds: not established"; else bad "lmi time limit: rc=$rc $(cat "$tmp/tlme")"; fi
for v in 0 -1 nan inf; do
  "$tfgen" sos "$ex64" --solver-seconds $v --out "$tmp/bs" >/dev/null 2>"$tmp/bse"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "--solver-seconds" "$tmp/bse" && [ ! -e "$tmp/bs" ]; then ok "--solver-seconds $v: exit 2"; else bad "--solver-seconds $v: rc=$rc $(cat "$tmp/bse")"; fi
done
"$tfgen" sos --certificate "$tmp/d8/ex6_4.certificate.json" --solver-seconds 5 >/dev/null 2>"$tmp/bse"; rc=$?
if [ $rc -eq 2 ] && grep -q -- "--solver-seconds: has no effect with --certificate" "$tmp/bse"; then ok "--solver-seconds with --certificate: exit 2"; else bad "--solver-seconds --certificate: rc=$rc $(cat "$tmp/bse")"; fi

# --- The coefficient rule: exit 2 at once, one line naming the key or option ---
bigcheck() {  # pattern, then the tfgen arguments
  local pattern=$1; shift
  timeout 20 "$tfgen" "$@" >"$tmp/o" 2>"$tmp/e"; local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -qE -- "$pattern" "$tmp/e" && [ "$(left)" -eq 0 ]; then ok "rc=2 $(cat "$tmp/e")"
  else bad "want rc=2 /$pattern/, got rc=$rc: $(head -c 300 "$tmp/e")"; fi
}
bigcheck "^tfgen: error: --check: the number about -?1e400 is outside the coefficient range" sos "$ex64" --check "u=-1e400*x1"
bigcheck "^tfgen: error: --check: the number about -?1e400 is outside" sos "$ex64" --check "u=-10^400*x1"
bigcheck "^tfgen: error: --check: the number about -?1e120 is outside" sos "$ex64" --check "u=-(10^60*x1)^2"
bigcheck "^tfgen: error: --check: the number about 1e-200 is outside" sos "$ex64" --check "u=-1e-200*x1"
sed 's/"b": "3\*x1^2/"b": "3*10^200*x1^2/' "$ex64" >"$tmp/bigb.json"
bigcheck "^tfgen: error: [^ ]*: density.b: the number about 3e200 is outside" sos "$tmp/bigb.json" --out "$tmp/bb"
sed 's/"b": "3\*x1^2/"b": "10^60*x1^2/; s/2\*x2^2"/10^(-60)*x2^2"/' "$ex64" >"$tmp/span.json"
bigcheck "^tfgen: error: [^ ]*: density.b: its coefficients span more than 100 decades" sos "$tmp/span.json" --out "$tmp/bb"
sed 's/"x2 - x1^3 + x1^2"/"x2 - 1e150*x1^3 + x1^2"/' "$ex64" >"$tmp/bigf.json"
bigcheck "^tfgen: error: [^ ]*: f\[0\]: the number about -1e150 is outside" sos "$tmp/bigf.json" --out "$tmp/bb"
bigcheck "^tfgen: error: [^ ]*: density.alpha: the number about 1e300 is outside" sos <(sed 's/"alpha": 4/"alpha": "1e300"/' "$ex64") --out "$tmp/bb"
bigcheck "^tfgen: error: --decay: the number about 1e200 is outside" lmi "$src/examples/convex/pendulum.json" --decay 1e200 --out "$tmp/bb"
printf '%s' "{$H, \"f\": [\"x2\", \"0\"], \"lmi\": {\"A\": [[0, 1], [\"1e300\", 0]], \"B\": [[0], [1]]}}" >"$tmp/biga.json"
bigcheck "^tfgen: error: [^ ]*: lmi.A\[1\]\[0\]: the number about 1e300 is outside" lmi "$tmp/biga.json" --out "$tmp/bb"

# --- Signals: SIGTERM / SIGHUP during a solve kill CSDP and remove tfgen-csdp-* ---
# (env --default-signal=INT: a background job of a script starts with SIGINT ignored)
for sig in TERM HUP INT; do
  env --default-signal=INT "$tfgen" sos "$ex65" --out "$tmp/sig" >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 6000); do [ "$(left)" -gt 0 ] && break; sleep 0.02; done  # up to 120 s: set-up is slow under load
  seen=$(left)
  kill -s $sig $pid; wait $pid 2>/dev/null; rc=$?
  sleep 0.1
  if [ "$seen" -gt 0 ] && [ "$(left)" -eq 0 ] && [ $rc -gt 128 ] && ! pgrep -P $pid >/dev/null; then ok "SIG$sig during a solve: rc=$rc, no tfgen-csdp-* left"
  else bad "SIG$sig: seen=$seen left=$(left) rc=$rc"; fi
done

echo "$fails failure(s)"
[ $fails -eq 0 ]
