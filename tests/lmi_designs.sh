#!/usr/bin/env bash
# The LMI designs of docs/convex.md (spec convex-synthesis.md 2.1), each
# checked here independently of tfgen: min-gain with a decay on the thesis's
# pendulum (poles by numpy, ||K|| against the thesis's 464), pole regions
# (disk and sector where the half-plane alone leaves poles outside), H2
# against the LQR optimum (SciPy's Riccati solver), H-infinity against the
# closed loop's norm and the smallest achievable gamma (bisection on the
# full-information Riccati equation), robust over a box, an input bound; and
# tfsim state of these controllers: |u| of the runs from x0 against --umax,
# the family of a --robust design over the box's vertices.
set -u
tfgen=$1; tfsim=$2; src=$3
py=/usr/bin/python3
export PYTHONPATH="$src/tests${PYTHONPATH:+:$PYTHONPATH}"  # lmi_check.py: the independent side
ex=$src/examples/convex
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
run() {  # run NAME ARGS...: tfgen lmi ARGS --out $tmp/NAME, exit 0 expected
  local name=$1; shift
  if "$tfgen" lmi "$@" --out "$tmp/$name" >"$tmp/$name.txt" 2>&1; then return 0; fi
  bad "$name: tfgen lmi $* failed: $(tail -3 "$tmp/$name.txt")"; return 1
}

# --- min-gain with decay 1 on the pendulum: every pole left of -1, ||K|| < 464 ---
if run mg "$ex/pendulum.json" --objective min-gain --decay 1; then
  $py - "$tmp/mg/pendulum.json" <<'PY' && ok "min-gain --decay 1: poles < -1 (numpy), ||K|| < 464" || bad "min-gain pendulum"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
from scipy.signal import place_poles
m = json.load(open(sys.argv[1]))
K = K_of(sys.argv[1])
A, B = pendulum_AB()  # Example 6.1 at 0, independently of tfgen
ev = np.linalg.eigvals(A + B @ K)
nk = np.linalg.norm(K, 2)
pp = np.linalg.norm(place_poles(A, B, [-1.1, -1.2, -1.3, -1.4]).gain_matrix, 2)
print("||K|| =", nk, "poles", ev, "(thesis 464; pole placement at -1.1..-1.4 (SciPy):", pp, ")")
assert max(ev.real) < -1, ev
assert nk < 464, nk
assert m["design"]["objective"] == "min-gain" and m["certificate"]["certified"] == "exact"
assert abs(m["norm_K"] - nk) < 1e-6 * nk
PY
  grep -q "exact LDL^T: holds" "$tmp/mg.txt" || bad "min-gain: no exact certificate"
fi
# a faster decay (spec 2.1's gain block leaves the solver at the edge here): K Q K' <= kappa I certifies it
if run mg5 "$ex/pendulum.json" --decay 5 && grep -q "^objective min-gain: ||K|| <= .* (K Q K' <= kappa I with Q >= I" "$tmp/mg5.txt" &&
   grep -q "exact LDL^T: holds" "$tmp/mg5.txt"; then
  $py - "$tmp/mg5/pendulum.json" <<'PY' && ok "min-gain --decay 5: K Q K' <= kappa I, exact, poles < -5 and ||K|| <= sqrt(kappa) (numpy)" || bad "min-gain decay 5"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
m = json.load(open(sys.argv[1]))
K = K_of(sys.argv[1])
A, B = pendulum_AB()
ev = np.linalg.eigvals(A + B @ K)
print("||K|| =", np.linalg.norm(K, 2), "bound", m["design"]["bound"], "poles", ev)
assert max(ev.real) < -5 and np.linalg.norm(K, 2) <= m["design"]["bound"] * (1 + 1e-9)
assert m["design"]["gain_block"] == "K Q K' <= kappa I" and m["certificate"]["certified"] == "exact"
PY
else bad "min-gain --decay 5: $(tail -2 "$tmp/mg5.txt")"; fi
# the default objective is min-gain with the file's decay
if run def "$ex/pendulum.json" && grep -q "objective min-gain" "$tmp/def.txt"; then ok "default objective min-gain"; else bad "default objective"; fi

# --- regions: the half-plane alone leaves poles outside the disk and the sector; the intersection does not ---
HP=halfplane:1; REG="halfplane:1,disk:1:9,sector:45"
if run hp "$ex/pendulum.json" --region $HP && run reg "$ex/pendulum.json" --region "$REG"; then
  $py - "$tmp/hp/pendulum.json" "$tmp/reg/pendulum.json" <<'PY' && ok "regions: $REG puts every pole inside, $HP alone does not (numpy)" || bad "regions"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
A, B = pendulum_AB()
def poles(f):
    return np.linalg.eigvals(A + B @ K_of(f))
def inside(s):  # Re s < -1, |s + 1| < 9, damping >= cos 45
    return s.real < -1 and abs(s + 1) < 9 and abs(s.imag) < -s.real
hp, reg = poles(sys.argv[1]), poles(sys.argv[2])
print("half-plane:", hp, "region:", reg)
assert all(s.real < -1 for s in hp) and not all(inside(s) for s in hp), hp
assert all(inside(s) for s in reg), reg
PY
fi

# the issue's command: |s| < 20 and the 45-degree sector beside Re s < -1
REG2="halfplane:1,disk:0:20,sector:45"
if run reg2 "$ex/pendulum.json" --region "$REG2" --objective min-gain; then
  $py - "$tmp/hp/pendulum.json" "$tmp/reg2/pendulum.json" <<'PY' && ok "regions: $REG2 puts every pole inside, $HP alone does not (numpy)" || bad "regions $REG2"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
A, B = pendulum_AB()
def poles(f):
    return np.linalg.eigvals(A + B @ K_of(f))
def inside(s): return s.real < -1 and abs(s) < 20 and abs(s.imag) < -s.real
hp, reg = poles(sys.argv[1]), poles(sys.argv[2])
print("half-plane:", hp, "region:", reg)
assert not all(inside(s) for s in hp) and all(inside(s) for s in reg), (hp, reg)
PY
fi

# --- H2 on a problem with C'D = 0: the LQR optimum (SciPy's Riccati solver) ---
if run h2 "$ex/h2_plant.json" --objective h2; then
  $py - "$tmp/h2/h2_plant.json" <<'PY' && ok "h2: the LMI optimum's H2 norm equals the LQR's (SciPy Riccati) to 1e-4" || bad "h2 against LQR"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov
m = json.load(open(sys.argv[1]))
A = np.array([[0, 1, 0], [0, 0, 1], [1, 2, -1.0]]); B = np.array([[0], [0], [1.0]])
Bw = np.eye(3); C = np.vstack([np.eye(3), np.zeros((1, 3))]); D = np.array([[0], [0], [0], [1.0]])
X = solve_continuous_are(A, B, C.T @ C, D.T @ D)
lqr = np.sqrt(np.trace(Bw.T @ X @ Bw))
K = K_of(sys.argv[1])
Acl = A + B @ K; Cz = C + D @ K
G = solve_continuous_lyapunov(Acl, -Bw @ Bw.T)
h2 = np.sqrt(np.trace(Cz @ G @ Cz.T))
print("LQR", lqr, "LMI design", h2, "tfgen's Gramian", m["design"]["h2"], "LMI bound", m["design"]["bound"])
assert abs(h2 - lqr) <= 1e-4 * lqr
assert abs(m["design"]["h2"] - h2) <= 1e-8 * h2 and m["design"]["bound"] >= h2 * (1 - 1e-9)
PY
fi

# --- H-infinity: gamma bounds the closed loop's norm, within 1 % of the smallest achievable ---
if run hinf "$ex/h2_plant.json" --objective hinf; then
  $py - "$tmp/hinf/h2_plant.json" <<'PY' && ok "hinf: gamma >= ||T_zw||_inf (Hamiltonian bisection in the test), within 1 % of the optimum (Riccati bisection)" || bad "hinf"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
m = json.load(open(sys.argv[1]))
A = np.array([[0, 1, 0], [0, 0, 1], [1, 2, -1.0]]); B = np.array([[0], [0], [1.0]])
Bw = np.eye(3); C = np.vstack([np.eye(3), np.zeros((1, 3))]); D = np.array([[0], [0], [0], [1.0]])
K = K_of(sys.argv[1])
Acl = A + B @ K; Cz = C + D @ K
assert max(np.linalg.eigvals(Acl).real) < 0
gamma = m["design"]["bound"]
w = np.concatenate([[0], np.logspace(-4, 4, 20000)])
sweep = max(np.linalg.svd(Cz @ np.linalg.solve(1j * x * np.eye(3) - Acl, Bw), compute_uv=False)[0] for x in w)
norm = hinf_norm(Acl, Bw, Cz, sweep, 2 * sweep + 1)  # from above; the sweep bounds it from below
assert sweep <= norm * (1 + 1e-9) and hinf_below(Acl, Bw, Cz, gamma * (1 + 1e-12)), (sweep, norm, gamma)
# full information: gamma achievable iff A'X + XA + C'C - X(B (D'D)^-1 B' - Bw Bw'/g^2) X = 0 has a stabilising X >= 0
def achievable(g):
    R = B @ np.linalg.inv(D.T @ D) @ B.T - Bw @ Bw.T / g**2
    H = np.block([[A, -R], [-C.T @ C, -A.T]])
    ev, V = np.linalg.eig(H)
    if min(abs(ev.real)) < 1e-9: return False
    U = V[:, ev.real < 0]; X = np.real(U[3:] @ np.linalg.inv(U[:3]))
    return bool(np.all(np.linalg.eigvalsh((X + X.T) / 2) >= -1e-9))
lo, hi = 1e-6, 1e6
for _ in range(200):
    mid = np.sqrt(lo * hi)
    lo, hi = (lo, mid) if achievable(mid) else (mid, hi)
print("gamma", gamma, "closed-loop norm (Hamiltonian bisection)", norm, "sweep", sweep, "tfgen's", m["design"]["hinf"], "optimum", hi)
assert norm <= gamma and m["design"]["hinf"] <= gamma
assert abs(m["design"]["hinf"] - norm) <= 1e-4 * norm
assert gamma <= 1.01 * hi
PY
fi

# --- the pendulum with a performance channel (B_w = I, z = (x, u)): H2 = the LQR optimum (SciPy), and both
# designs below the thesis's K's norms (computed here: H2 by the Gramian, H-infinity by Hamiltonian bisection) ---
if run ph2 "$ex/pendulum_perf.json" --objective h2 && run phinf "$ex/pendulum_perf.json" --objective hinf; then
  $py - "$tmp/ph2/pendulum_perf.json" "$tmp/phinf/pendulum_perf.json" <<'PY' && ok "pendulum_perf: h2 = LQR (SciPy) to 1e-4, h2 and hinf below the thesis's K's" || bad "pendulum_perf h2/hinf"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov
A, B = pendulum_AB()
Bw = np.eye(4); C = np.vstack([np.eye(4), np.zeros((1, 4))]); D = np.array([[0], [0], [0], [0], [1.0]])
K = K_of
def h2(k): return h2_norm(A + B @ k, Bw, C + D @ k)
def hinf(k): return hinf_norm(A + B @ k, Bw, C + D @ k)
X = solve_continuous_are(A, B, C.T @ C, D.T @ D)
lqr = np.sqrt(np.trace(Bw.T @ X @ Bw))
thesis = np.array([[54.33, 67.77, 445.83, 96.79]])
k2, ki = K(sys.argv[1]), K(sys.argv[2])
print("h2: design", h2(k2), "LQR", lqr, "thesis K", h2(thesis), "| hinf: design", hinf(ki), "gamma",
      json.load(open(sys.argv[2]))["design"]["bound"], "thesis K", hinf(thesis))
assert abs(h2(k2) - lqr) <= 1e-4 * lqr and h2(k2) < h2(thesis)
assert hinf(ki) <= json.load(open(sys.argv[2]))["design"]["bound"] and hinf(ki) < hinf(thesis)
PY
fi

# --- robust: the centre design fails at a vertex of the box, the robust one holds at every vertex and on a grid ---
if run centre "$ex/pendulum_box.json" --decay 0.5 && run robust "$ex/pendulum_box.json" --robust --decay 0.5; then
  grep -q "^vertex .*fails$" "$tmp/centre.txt" || bad "robust: the centre design holds at every vertex (the test shows nothing)"
  grep -q "^vertex .*fails$" "$tmp/robust.txt" && bad "robust: a vertex fails: $(grep fails "$tmp/robust.txt")"
  $py - "$tmp/centre/pendulum_box.json" "$tmp/robust/pendulum_box.json" <<'PY' && ok "robust: the centre design leaves the box's decay 0.5, the robust one holds on a 9x9 grid (numpy)" || bad "robust"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
K = K_of
def worst(k):
    return max(max(np.linalg.eigvals(A + B @ k).real) for A, B in (pendulum_AB(a, b) for a in np.linspace(0.5, 1.5, 9) for b in np.linspace(0.6, 1.4, 9)))
wc, wr = worst(K(sys.argv[1])), worst(K(sys.argv[2]))
print("largest Re eig on the box: centre design", wc, "robust", wr)
assert wc > -0.5 and wr < -0.5
m = json.load(open(sys.argv[2]))["design"]
assert m["robust"] and m["affine_in_p"] and m["grid"]["outside"] == 0 and all(v["holds"] for v in m["vertices"])
PY
fi

# tfsim state of the robust design: one run per vertex of the box (the default for a --robust
# controller), every one converging on the nonlinear plant, the family in one figure; the centre
# design at the same vertices: a run that does not converge
X0B=0.05,0,0.05,0
if "$tfsim" state "$ex/pendulum_box.json" --controller "$tmp/robust/pendulum_box.hpp" --x0 $X0B --t-end 15 \
     --out "$tmp/rs" >"$tmp/rs.txt" 2>&1 &&
   "$tfsim" state "$ex/pendulum_box.json" --controller "$tmp/centre/pendulum_box.hpp" --x0 $X0B --t-end 15 \
     --param a=0.5,1.5 --param b=0.6,1.4 --no-plots --out "$tmp/cs" >"$tmp/cs.txt" 2>&1; then
  $py - "$tmp/rs/summary.json" "$tmp/cs/summary.json" "$tmp/rs" <<'PY' && ok "tfsim state --robust controller: the 4 vertices of the box, all converge (the centre design's do not), family.png" || bad "tfsim state robust family"
import json, sys, os
r, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
ps = sorted((x["p"]["a"], x["p"]["b"]) for x in r["runs"])
print("robust runs:", [(x["p"], x["outcome"]) for x in r["runs"]], "centre design:", [(x["p"], x["outcome"]) for x in c["runs"]])
assert ps == [(0.5, 0.6), (0.5, 1.4), (1.5, 0.6), (1.5, 1.4)], ps
assert r["design"]["robust"] and r["design"]["at_vertices"] and r["design"]["converged"] == 4
assert all(x["converged"] for x in r["runs"]) and not all(x["converged"] for x in c["runs"])
assert "design" not in c  # a centre design: no robust section
rep = open(os.path.join(sys.argv[3], "report.md")).read()
assert "4 runs at the vertices of the parameter box, 4 converged" in rep, rep
if not "no figures" in rep: assert os.path.getsize(os.path.join(sys.argv[3], "family.png")) > 0 and "family.png" in rep
PY
else bad "tfsim state robust: $(tail -3 "$tmp/rs.txt" "$tmp/cs.txt")"; fi

# not affine in p (a^2 on the gravity term): the vertices are a heuristic, the grid is the check
$py - "$ex/pendulum_box.json" "$tmp/sq.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["name"] = "pendulum_sq"; d["parameters"] = {"a": [0.8, 1.2], "b": [0.8, 1.2]}
d["f"][3] = d["f"][3].replace("a*20601", "a^2*20601"); json.dump(d, open(sys.argv[2], "w"))
PY
if run sq "$tmp/sq.json" --robust && grep -q "not affine in p: the vertices are a heuristic): 0 with a pole outside" "$tmp/sq.txt"; then
  $py - "$tmp/sq/pendulum_sq.json" <<'PY' && ok "robust, not affine in p: said so, every pole of a 9x9 grid left of -0.5 (numpy)" || bad "robust not affine"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
m = json.load(open(sys.argv[1]))
K = K_of(sys.argv[1])
worst = max(max(np.linalg.eigvals(A + B @ K).real)
            for A, B in (pendulum_AB(a * a, b) for a in np.linspace(0.8, 1.2, 9) for b in np.linspace(0.8, 1.2, 9)))
print("largest Re eig on the box", worst)
assert worst < -0.5 and m["design"]["affine_in_p"] is False and m["design"]["grid"]["outside"] == 0
PY
else bad "robust not affine: $(grep grid "$tmp/sq.txt")"; fi

# --- input bound: |u| <= 3 from the thesis's x0 (linear closed loop simulated by SciPy), where the
# min-gain design without the bound (the default run above) goes past 3 ---
X0=0.1,-2,0.2,-0.4
if run ub "$ex/pendulum.json" --decay 0 --umax 3 --x0 $X0; then
  $py - "$tmp/ub/pendulum.json" "$tmp/def/pendulum.json" "$X0" <<'PY' && ok "umax 3: simulated |u| from x0 stays under 3, the unbounded design's does not (SciPy expm)" || bad "umax"
import json, sys, numpy as np
from lmi_check import K_of, pendulum_AB, h2_norm, hinf_below, hinf_norm
from scipy.linalg import expm
K = K_of
m = json.load(open(sys.argv[1]))
x0 = np.array([float(v) for v in sys.argv[3].split(",")])
A, B = pendulum_AB()
def peak(k): return max(abs((k @ expm((A + B @ k) * t) @ x0)[0]) for t in np.linspace(0, 40, 4001))
ub, free = peak(K(sys.argv[1])), peak(K(sys.argv[2]))
print("max |u| from x0: bounded design", ub, "(ellipsoid bound", m["design"]["u_peak"], "), unbounded", free)
assert ub <= 3 and free > 3 and m["design"]["u_peak"] <= 3 * (1 + 1e-6) and m["design"]["x0_level"] <= 1 + 1e-6
PY
fi

# the same bound through tfsim state (x0: the design's): the simulated |u| of the linearised loop, where the
# ellipsoid bound is a guarantee, and of the nonlinear pendulum, both under 3; the unbounded design's over 3
ts() { local name=$1; shift; "$tfsim" state "$ex/pendulum.json" "$@" --t-end 40 --out "$tmp/$name" >"$tmp/$name.txt" 2>&1 ||
       bad "tfsim state $name: $(tail -3 "$tmp/$name.txt")"; }
ts ubl --controller "$tmp/ub/pendulum.hpp" --linearised; ts ubn --controller "$tmp/ub/pendulum.hpp"
ts free --controller "$tmp/def/pendulum.hpp" --linearised --x0 $X0 --no-plots
$py - "$tmp" "$X0" <<'PY' && ok "umax 3 in tfsim state: max |u| from x0 (trajectory.csv) < 3 linearised and nonlinear, reported against umax; unbounded design > 3" || bad "umax in tfsim state"
import json, sys, os, csv
t, x0 = sys.argv[1], [float(v) for v in sys.argv[2].split(",")]
def peak(name):
    rows = list(csv.DictReader(open(os.path.join(t, name, "run_01", "trajectory.csv"))))
    return max(abs(float(r["u"])) for r in rows)
for name in ("ubl", "ubn"):
    s = json.load(open(os.path.join(t, name, "summary.json")))
    u = peak(name)
    print(name, "max |u|", u, "summary", s["design"])
    assert len(s["runs"]) == 1 and list(s["runs"][0]["x0"].values()) == x0  # the design's x0
    # max_abs_u: over the integrator's samples, the CSV's rows among them
    assert u < 3 and u <= s["design"]["max_abs_u"] * (1 + 1e-12) and s["design"]["max_abs_u"] - u <= 1e-4 * u
    assert s["design"]["umax"] == 3 and s["design"]["within_umax"] and s["design"]["max_abs_u"] < 3
    assert "against umax = 3 of the design: within" in open(os.path.join(t, name, "report.md")).read()
    assert "umax: max |u| over the runs" in open(os.path.join(t, name + ".txt")).read()
gp = open(os.path.join(t, "ubn", "figures.gp")).read()
assert "3 with lines dt 2 lw 2 lc rgb '#d00000' title 'umax = 3'" in gp, gp
free = json.load(open(os.path.join(t, "free", "summary.json")))
print("unbounded design: max |u|", peak("free"))
assert peak("free") > 3 and "design" not in free
PY

# the issue's command: --umax 50 (min-gain at the file's decay) and its runs in tfsim state
if run u50 "$ex/pendulum.json" --umax 50 --x0 $X0 && grep -q "^input bound: max |u| on {x'Px <= 1} = .* (must be <= 50)" "$tmp/u50.txt"; then
  ts u50s --controller "$tmp/u50/pendulum.hpp" --no-plots
  $py - "$tmp/u50s/summary.json" <<'PY' && ok "umax 50: the ellipsoid bound holds, the simulated |u| from x0 stays under 50" || bad "umax 50"
import json, sys
s = json.load(open(sys.argv[1]))
print("max |u|", s["design"]["max_abs_u"], "run", s["runs"][0])
assert s["design"]["umax"] == 50 and s["design"]["max_abs_u"] < 50 and s["design"]["within_umax"]
PY
else bad "umax 50: $(tail -3 "$tmp/u50.txt")"; fi

# --- what each command prints: K, ||K||, the poles (at every vertex with --robust), the norm and its check ---
printed() {  # printed NAME PATTERN...: every pattern a line of tfgen's output
  local name=$1 p; shift
  for p in "$@"; do grep -q -- "$p" "$tmp/$name.txt" || { bad "$name prints no line '$p'"; return 1; }; done
}
common=("^K = " "^eig(A+BK) = " "||K|| = " "exact LDL^T: holds" "^wrote .*\.json$")
printed mg "${common[@]}" "^objective min-gain: ||K|| <= .* (K Q K' <= kappa I with Q >= I" &&
printed def "${common[@]}" "^objective min-gain: ||L|| <= .* (with Q >= I" &&
printed reg2 "${common[@]}" "^region disk:0:20$" "^region sector:45$" &&
printed h2 "${common[@]}" "^objective h2: ||T_zw||_2 <= .* (LMI); .* (Gramian, independent)$" &&
printed hinf "${common[@]}" "^objective hinf: ||T_zw||_inf < .* (LMI); .* (Hamiltonian bisection, independent)$" &&
printed robust "${common[@]}" "^vertex a=0.5 b=0.6: eig(A+BK) = .*; holds$" "^vertex a=1.5 b=1.4: eig(A+BK) = .*; holds$" &&
printed ub "${common[@]}" "^input bound: max |u| on {x'Px <= 1} = .* (must be <= 3)" &&
[ "$(grep -c '^vertex ' "$tmp/robust.txt")" -eq 4 ] &&
$py - "$tmp/reg2/pendulum.json" "$tmp/hinf/h2_plant.json" <<'PY' && ok "each prints K, ||K||, poles (per vertex), norms with their checks; the manifest records objective, region, the numbers" || bad "printed or manifest"
import json, sys
r, h = json.load(open(sys.argv[1]))["design"], json.load(open(sys.argv[2]))["design"]
assert r["objective"] == "min-gain" and r["region"] == ["halfplane:1", "disk:0:20", "sector:45"] and r["checks_hold"]
assert len(r["poles"]) == 4 and r["bound"] > 0
assert h["objective"] == "hinf" and h["hinf"] <= h["bound"] and h["checks_hold"]
PY

# --- bad input: one line naming the option, nothing written ---
for args in "--objective fastest" "--region disk:1" "--region sector:95" "--umax 5" "--umax 5 --x0 1,2" "--robust" \
            "--objective h2" "--objective min-gain --gain-bound 3"; do
  # shellcheck disable=SC2086
  "$tfgen" lmi "$ex/pendulum.json" $args --out "$tmp/badout" >"$tmp/bad.txt" 2>"$tmp/bad.err"; rc=$?
  opt=${args%% *}
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/bad.err")" -eq 1 ] && grep -q -- "^tfgen: error: .*--" "$tmp/bad.err" && [ ! -e "$tmp/badout" ]
  then ok "bad input '$args': exit 2, one line"; else bad "bad input '$args': rc=$rc $(cat "$tmp/bad.err")"; fi
done
# infeasible: not established, with what was tried
"$tfgen" lmi "$ex/pendulum.json" --region "halfplane:5,disk:1:2" --out "$tmp/inf" >"$tmp/inf.txt" 2>"$tmp/inf.err"; rc=$?
if [ $rc -eq 3 ] && grep -q "^tfgen: not established: .*objective min-gain.*region disk:1:2" "$tmp/inf.err" && ! grep -q "does not exist" "$tmp/inf.err"
then ok "infeasible regions: not established, exit 3, says what was tried"; else bad "infeasible: rc=$rc $(cat "$tmp/inf.err")"; fi

[ $fails -eq 0 ] && echo "all lmi design tests passed" || echo "$fails lmi design test(s) FAILED"
exit $((fails > 0))
