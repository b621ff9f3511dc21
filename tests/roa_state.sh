#!/usr/bin/env bash
# tfsim state --roa (spec region-of-attraction.md section 5): hand-made
# certificates whose gamma is below the best level min{V : dV/dt = 0, x != 0}
# (computed here along rays): every sample inside {V < gamma} converges, exit 0;
# a gamma too large for Van der Pol in reversed time (its set reaches beyond
# the unstable limit cycle): samples inside diverge, exit 1 naming the failure;
# a V that depends on a parameter of the box; the curve {V = gamma} of the
# figures; the examples three_state and x1x2_box; the peer of bench/roa.sh
# ((R1), gamma against the ray minimum); bad input (exit 2, one line,
# nothing written).
set -u
tfsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=$tmp/cache
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
# q FILE EXPR: a Python expression over the summary's "roa" object r is true
q() { $py -c "import json,sys; r=json.load(open('$1'))['roa']; sys.exit(0 if ($2) else 1)"; }
# raymin F1 F2 V: min{V : dV/dt = 0, x != 0} of a two-state system along 20000 rays, where
# dV/dt(r u) = r^2 a(u) + r^4 b(u) (quadratic V, F linear plus cubic): r^2 = -a/b where b > 0.
raymin() {
  $py - "$@" <<'EOF'
import math, sys
f1, f2, V = (compile(e.replace("^", "**"), "e", "eval") for e in sys.argv[1:4])
def at(e, x1, x2): return eval(e, {"x1": x1, "x2": x2})
def Vdot(x1, x2, h=1e-6):
    dV1 = (at(V, x1 + h, x2) - at(V, x1 - h, x2)) / (2 * h); dV2 = (at(V, x1, x2 + h) - at(V, x1, x2 - h)) / (2 * h)
    return dV1 * at(f1, x1, x2) + dV2 * at(f2, x1, x2)
best = math.inf
for k in range(20000):
    t = 2 * math.pi * k / 20000; c, s = math.cos(t), math.sin(t)
    # r = 1: a + b; r = 2: 4a + 16b
    a, b = (16 * Vdot(c, s) - Vdot(2 * c, 2 * s)) / 12, (Vdot(2 * c, 2 * s) - 4 * Vdot(c, s)) / 12
    if b > 0: best = min(best, -a / b * at(V, c, s))
print(f"{best:.6f}")
EOF
}
# below A B: the number A is below B
below() { $py -c "import sys; sys.exit(0 if $1 < $2 else 1)"; }
# roa FILE V GAMMA [PARAMS]: a hand-made certificate of a two-state problem
roa() { printf '{"kind": "region_of_attraction", "states": ["x1", "x2"], "parameters": [%s], "V": "%s", "gamma": "%s"}\n' "${4:-}" "$2" "$3" >"$1"; }

# x1' = -x1 + 2 x1^2 x2, x2' = -x2 (region of attraction {x1 x2 < 1}), V = x'x: best level 8/(3 sqrt 3) = 1.5396
cat >"$tmp/x1x2.json" <<'EOF'
{"name": "x1x2", "states": ["x1", "x2"], "f": ["-x1 + 2*x1^2*x2", "-x2"]}
EOF
m=$(raymin "-x1 + 2*x1^2*x2" "-x2" "x1^2 + x2^2")
below "abs($m - 8 / (3 * 3 ** 0.5))" 1e-4 && below 1.5 "$m" && ok "x1x2: the best level for x'x along rays is $m = 8/(3 sqrt 3), 3/2 below it" \
  || bad "x1x2 ray minimum $m"
roa "$tmp/x1x2.roa.json" "x1^2 + x2^2" "3/2"
"$tfsim" state "$tmp/x1x2.json" --basin x1=-3:3,x2=-3:3 --samples 2000 --t-end 20 --roa "$tmp/x1x2.roa.json" \
  --out "$tmp/a" --quiet >"$tmp/a.txt" 2>&1 \
  && q "$tmp/a/summary.json" "r['held'] and r['basins'][0]['inside'] > 200 and r['basins'][0]['inside_converged'] == r['basins'][0]['inside'] and r['basins'][0]['coverage'] == r['basins'][0]['inside_converged'] / r['basins'][0]['converged'] and 0 < r['basins'][0]['coverage'] < 1" \
  && grep -q "Certified region of attraction" "$tmp/a/report.md" \
  && ok "x1x2, V = x'x < 3/2: every sample inside converges (exit 0), coverage = inside / converged" \
  || bad "x1x2 with a valid gamma: $(cat "$tmp/a.txt")"
# the curve {V = gamma} of the basin figure: its points on V = 3/2, around the whole circle
$py - "$tmp/a/roa_basin_01.csv" <<'EOF' && ok "the curve V = 3/2 of the basin figure: on the level set, closed around 0" || bad "the curve V = gamma"
import sys, math
rows = [l.split(",") for l in open(sys.argv[1]).read().split("\n")[1:] if l]
pts = [(float(a), float(b)) for a, b in rows]
err = max(abs(a * a + b * b - 1.5) for a, b in pts)
angles = {int((math.atan2(b, a) + math.pi) / (2 * math.pi) * 36) % 36 for a, b in pts}
sys.exit(0 if len(pts) > 200 and err < 1e-3 and len(angles) == 36 else 1)
EOF
grep -q "roa_basin_01.csv" "$tmp/a/figures.gp" && ok "figures.gp draws the curve on the basin map" || bad "figures.gp without the curve"

# Van der Pol in reversed time, the Lyapunov-equation V (A'P + PA = -I): best level 2.3045
cat >"$tmp/vdp.json" <<'EOF'
{"name": "vdp", "states": ["x1", "x2"], "f": ["-x2", "x1 + (x1^2 - 1)*x2"]}
EOF
V="3/2*x1^2 - x1*x2 + x2^2"
m=$(raymin "-x2" "x1 + (x1^2 - 1)*x2" "$V")
below 2.3 "$m" && below "$m" 2.31 && ok "vdp: the best level of its quadratic V along rays is $m" || bad "vdp ray minimum $m"
roa "$tmp/vdp_ok.roa.json" "$V" "23/10"
"$tfsim" state "$tmp/vdp.json" --basin x1=-3:3,x2=-3:3 --samples 2000 --t-end 30 --bound 100 --roa "$tmp/vdp_ok.roa.json" \
  --portrait x1=-3:3,x2=-3:3 --out "$tmp/v" --quiet >"$tmp/v.txt" 2>&1 \
  && q "$tmp/v/summary.json" "r['held'] and r['basins'][0]['inside'] > 300 and r['basins'][0]['inside_not_converged'] == 0" \
  && grep -q "roa_portrait_01.csv" "$tmp/v/figures.gp" \
  && ok "vdp, V < 23/10: every sample inside converges (exit 0); the curve on the portrait" || bad "vdp valid: $(cat "$tmp/v.txt")"
# gamma = 10: the set reaches (2.58, 0), beyond the limit cycle through about (2.0, 0)
roa "$tmp/vdp_bad.roa.json" "$V" "10"
"$tfsim" state "$tmp/vdp.json" --basin x1=-3:3,x2=-3:3 --samples 2000 --t-end 30 --bound 100 --roa "$tmp/vdp_bad.roa.json" \
  --out "$tmp/w" --quiet >"$tmp/w.txt" 2>&1
rc=$?
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/w.txt")" -eq 1 ] && grep -q "start inside {V < 10} did not converge (first: sample .*diverged): a failure of the certificate or of the simulation" "$tmp/w.txt" \
  && q "$tmp/w/summary.json" "not r['held'] and r['basins'][0]['inside_not_converged'] > 100 and r['basins'][0]['failures'][0]['outcome'] == 'diverged' and len(r['basins'][0]['failures']) == 10" \
  && grep -q "FAILED" "$tmp/w/report.md" \
  && ok "vdp, gamma = 10 too large: samples inside diverge, exit 1 naming the failure" || bad "vdp wrong gamma: rc $rc, $(cat "$tmp/w.txt")"
# a V whose {V < 1} has two components, around 0 and around (3, 0) beyond the limit cycle: the certificate covers
# the one around 0 (the segment from 0 to x(0) inside), so (3, 0.1), which diverges, is not inside; nor is its curve drawn
roa "$tmp/two.roa.json" "(x1^2 + x2^2)*((x1 - 3)^2 + x2^2)" "1"
"$tfsim" state "$tmp/vdp.json" --basin x1=-4:4,x2=-4:4 --samples 4000 --t-end 30 --bound 100 --roa "$tmp/two.roa.json" \
  --out "$tmp/two" --quiet >"$tmp/two.txt" 2>&1 \
  && q "$tmp/two/summary.json" "r['held'] and r['basins'][0]['inside'] > 10" \
  && $py -c "import sys; rows = [l.split(',') for l in open('$tmp/two/roa_basin_01.csv').read().split('\n')[1:] if l]; sys.exit(0 if rows and max(float(a) for a, b in rows) < 0.5 else 1)" \
  && "$tfsim" state "$tmp/vdp.json" --x0 "3,0.1;0.1,0.1" --t-end 30 --bound 100 --roa "$tmp/two.roa.json" --out "$tmp/two2" --quiet \
  && q "$tmp/two2/summary.json" "[(x['inside'], x['converged']) for x in r['runs']] == [(False, False), (True, True)]" \
  && ok "two components of {V < 1}: only the one around 0 counts and is drawn; (3, 0.1) diverges outside it" \
  || bad "two components: $(cat "$tmp/two.txt")"
# a run from --x0 inside the wrong set that diverges is a failure too
"$tfsim" state "$tmp/vdp.json" --x0 2.3,0 --t-end 30 --bound 100 --roa "$tmp/vdp_bad.roa.json" --out "$tmp/w2" --quiet >/dev/null 2>&1
[ $? -eq 1 ] && q "$tmp/w2/summary.json" "r['runs'] == [{'id': 'run_01', 'inside': True, 'converged': False}]" \
  && ok "vdp, gamma = 10: the run from (2.3, 0) starts inside and diverges, exit 1" || bad "vdp wrong gamma, --x0"

# a parameter box: x1' = -x1 + p x1^2 x2, p in [1, 2], and V = p (x1^2 + x2^2) / 2: {V < 3/2} is r^2 < 3/p,
# inside the best r^2 = 16 / (3 sqrt 3 p) for every p; gamma = 3 is not (for p = 1: r^2 < 6 > 3.08)
cat >"$tmp/px.json" <<'EOF'
{"name": "px", "states": ["x1", "x2"], "parameters": {"p": [1, 2]}, "f": ["-x1 + p*x1^2*x2", "-x2"]}
EOF
roa "$tmp/px.roa.json" "p*(x1^2 + x2^2)/2" "3/2" '"p"'
"$tfsim" state "$tmp/px.json" --basin x1=-3:3,x2=-3:3 --samples 1000 --t-end 20 --roa "$tmp/px.roa.json" --out "$tmp/p" \
  --quiet --no-plots >"$tmp/p.txt" 2>&1 \
  && q "$tmp/p/summary.json" "r['held'] and [b['p']['p'] for b in r['basins']] == [1, 1.5, 2] and r['basins'][0]['inside'] > 1.6 * r['basins'][2]['inside'] > 0" \
  && ok "parameter box: V(x, p) < 3/2 for p = 1, 1.5, 2, every sample inside converges, the set shrinks with p" \
  || bad "parameter box: $(cat "$tmp/p.txt")"
roa "$tmp/px_bad.roa.json" "p*(x1^2 + x2^2)/2" "3" '"p"'
"$tfsim" state "$tmp/px.json" --basin x1=-3:3,x2=-3:3 --samples 1000 --t-end 20 --roa "$tmp/px_bad.roa.json" --out "$tmp/p2" \
  --quiet --no-plots >/dev/null 2>&1
[ $? -eq 1 ] && q "$tmp/p2/summary.json" "r['basins'][0]['inside_not_converged'] > 0" \
  && ok "parameter box, gamma = 3: samples inside diverge for p = 1, exit 1" || bad "parameter box, wrong gamma"

# the examples of examples/roa: the 3-state chain with its Lyapunov-equation V below the peer's level 1.7737,
# the parameter box with V = x'x below the best level 16/(3 sqrt 3 p) of its worst p = 2
ex=$src/examples/roa
printf '{"kind": "region_of_attraction", "states": ["x1", "x2", "x3"], "parameters": [], "V": "%s", "gamma": "177/100"}\n' \
  "3/4*x1^2 + 1/2*x1*x2 - 1/2*x1*x3 + 3/4*x2^2 + 1/2*x2*x3 + 3/4*x3^2" >"$tmp/three.roa.json"
"$tfsim" state "$ex/three_state.json" --basin x1=-3:3,x2=-3:3,x3=-3:3 --samples 2000 --bound 100 --roa "$tmp/three.roa.json" \
  --out "$tmp/t3" --quiet --no-plots >"$tmp/t3.txt" 2>&1 \
  && q "$tmp/t3/summary.json" "r['held'] and r['basins'][0]['inside'] > 100" \
  && ok "three_state: every sample inside V < 177/100 converges" || bad "three_state: $(cat "$tmp/t3.txt")"
roa "$tmp/box.roa.json" "x1^2 + x2^2" "3/2" '"p"'
"$tfsim" state "$ex/x1x2_box.json" --basin x1=-3:3,x2=-3:3 --samples 1000 --roa "$tmp/box.roa.json" --out "$tmp/xb" \
  --quiet --no-plots >"$tmp/xb.txt" 2>&1 \
  && q "$tmp/xb/summary.json" "r['held'] and len(r['basins']) == 3 and min(b['inside'] for b in r['basins']) > 100" \
  && ok "x1x2_box: every sample inside x'x < 3/2 converges for p = 1, 1.5, 2" || bad "x1x2_box: $(cat "$tmp/xb.txt")"

# the SymPy + cvxopt peer of bench/roa.sh, (R1) with V fixed: gamma within 1e-3 of the ray minimum, not above it
peer() {  # PROBLEM RAYMIN [ARGS]: the peer's gamma against RAYMIN
  local f=$1 m=$2; shift 2
  $py "$src/bench/roa_peer.py" "$f" "$@" >"$tmp/peer.json" 2>"$tmp/peer.err" \
    && $py -c "import json,sys; g=json.load(open('$tmp/peer.json'))['gamma']; sys.exit(0 if g and $m * (1 - 1e-3) < g <= $m * (1 + 1e-6) else 1)"
}
m=$(raymin "-x1 + 2*x1^2*x2" "-x2" "x1^2 + x2^2")
peer "$tmp/x1x2.json" "$m" --V "x1^2 + x2^2" && ok "peer: x1x2, V = x'x: gamma within 1e-3 of the ray minimum $m" \
  || bad "peer x1x2: $(cat "$tmp/peer.json" "$tmp/peer.err")"
m=$(raymin "-x2" "x1 + (x1^2 - 1)*x2" "$V")
peer "$tmp/vdp.json" "$m" && ok "peer: vdp, the Lyapunov-equation V: gamma within 1e-3 of the ray minimum $m" \
  || bad "peer vdp: $(cat "$tmp/peer.json" "$tmp/peer.err")"

# bad input: one line, exit 2, nothing written
badcase() {  # WHAT FILE PATTERN
  "$tfsim" state "$tmp/vdp.json" --x0 1,0 --roa "$2" --out "$tmp/bad" >"$tmp/bad.txt" 2>&1
  local rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/bad.txt")" -eq 1 ] && grep -q -- "$3" "$tmp/bad.txt" && [ ! -e "$tmp/bad" ] \
    && ok "bad input, $1: $(cat "$tmp/bad.txt")" || bad "bad input $1: rc $rc, $(cat "$tmp/bad.txt")"
}
roa "$tmp/b1.json" "x1^2 + x2^2" "1"
sed -i 's/\["x1", "x2"\]/["x2", "x1"]/' "$tmp/b1.json"
badcase "states of another problem" "$tmp/b1.json" "states: (x2, x1) but problem vdp has (x1, x2)"
echo '{"kind": "density", "states": ["x1", "x2"]}' >"$tmp/b2.json"
badcase "not a region_of_attraction file" "$tmp/b2.json" "kind: not a region_of_attraction certificate"
roa "$tmp/b3.json" "x1^2 + x2^2" "1" '"p"'
badcase "parameters of another problem" "$tmp/b3.json" "parameters: (p) but problem vdp has ()"
roa "$tmp/b4.json" "sin(x1)^2 + x2^2" "1"
badcase "V not a polynomial" "$tmp/b4.json" "V: 'sin(x1)^2 + x2^2' is not a polynomial"
roa "$tmp/b5.json" "x1^2 + x2^2" "-1/2"
badcase "gamma not positive" "$tmp/b5.json" "gamma: '-1/2' must be > 0"
badcase "no such file" "$tmp/none.json" "cannot read the file"

echo "roa_state: $fails failed"
[ $fails -eq 0 ]
