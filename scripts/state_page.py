#!/usr/bin/python3
"""docs/convex-loops.md from the runs of scripts/state_report.sh (their
summary.json files). usage: state_page.py RUNS_DIR > docs/convex-loops.md"""
import json, math, sys

runs = sys.argv[1]
S = lambda name: json.load(open(f"{runs}/{name}/summary.json"))
g = lambda v: "-" if v is None else f"{v:.3g}"
man = lambda name: json.load(open(f"{runs}/ctl/{name}/{name}.json"))


def xfmt(d):
    return "(" + ", ".join(g(v) for v in d.values()) + ")"


def eq_table(s):
    rows = ["| equilibrium | type | eigenvalues of the closed loop's Jacobian |", "|---|---|---|"]
    for e in s["portraits"][0]["equilibria"]:
        ev = ", ".join(g(a) if b == 0 else f"{g(a)} {'+' if b > 0 else '-'} {g(abs(b))}i" for a, b in e["eigenvalues"])
        rows.append(f"| {xfmt(e['x'])} | {e['type']} | {ev} |")
    return "\n".join(rows)


def run_table(s, extra=(), label=None):
    """The runs of summary s; `label` (heading, cell) puts a first column before them."""
    first = f"| {label[0]} " if label else ""
    head = first + "| x(0) | p | outcome | final \\|x\\| | t to 1e-3 \\|x(0)\\| | max \\|u\\| |" + "".join(f" {h} |" for h, _ in extra)
    rows = [head, "|" + "---|" * (6 + len(extra) + (1 if label else 0))]
    for r in s["runs"]:
        p = ", ".join(f"{k} = {g(v)}" for k, v in r["p"].items()) or "-"
        cells = "".join(f" {g(r.get(k))} |" for _, k in extra)
        rows.append((f"| {label[1]} " if label else "") + f"| {xfmt(r['x0'])} | {p} | {r['outcome']} | {g(r['final_norm'])} | {g(r['t_1e-3'])} | {g(r.get('max_abs_u'))} |{cells}")
    return "\n".join(rows)


def basin_line(b):
    n = b["samples"]
    p = ", ".join(f"{k} = {g(v)}" for k, v in b["p"].items())
    return (f"| {p or '-'} | {n} | {b['converged']} ({100 * b['converged'] / n:.2f} %) | {b['diverged']} | {b['slow']} "
            f"| {g(b['t_converge_median'])} s | {g(b['t_converge_p95'])} s | {g(b.get('min_G'))} |")


BASIN_HEAD = "| p | samples | converged | diverged | slow | median t to converge | 95th percentile | min G |\n|---|---|---|---|---|---|---|---|"

lin, non, pb = S("fig6_2_linear"), S("fig6_2"), S("pendulum_basin")
K = man("pendulum")["controller"]["K"][0]
f63, f64, f65, f66, f71 = S("fig6_3"), S("fig6_4"), S("fig6_5"), S("fig6_6"), S("fig7_1")
b64, b64s, b73 = S("basin6_4"), S("basin6_4_20s"), S("basin7_3")
pend_rows = [l.split(",") for l in open(f"{runs}/pendulum_basin/basin_01.csv").read().split("\n")[1:] if l]
conv_angles = sorted(float(r[4]) for r in pend_rows if r[1] == "0")
lost_angles = sorted(float(r[4]) for r in pend_rows if r[1] != "0")
inner_lo = max([a for a in lost_angles if a < 0], default=-math.inf)
inner_hi = min([a for a in lost_angles if a > 0], default=math.inf)
caught_lo = min(a for a in conv_angles if a > inner_lo)
caught_hi = max(a for a in conv_angles if a < inner_hi)
inside = sum(caught_lo <= a <= caught_hi for a in conv_angles)
fast_pole = min(e[0] for e in S("pendulum_poles")["portraits"][0]["equilibria"][0]["eigenvalues"])
slow_eigs = f65["portraits"][0]["equilibria"][0]["eigenvalues"][0]
port65 = f65["portraits"][0]
port71 = f71["portraits"][0]

print(f"""# Part II in closed loop: the thesis's figures with `tfsim state`

Written by `scripts/state_report.sh` from its runs (`runs/state/`); do not
edit by hand (`tests/docs_stale.sh` regenerates it and compares). Every
number below is read from a run's `summary.json`. The thesis's figures are
pictures without numbers; what it says about them is quoted, and set against
what the runs measure. `docs/convex.md` explains `tfsim state` itself.

The controllers are the ones `tfgen lmi` / `tfgen sos` synthesise from
`examples/convex/` (exact certificates), not the thesis's printed ones (those
fail `--check`, `docs/convex.md`); the plants are generated from the same
problem files. A run *converges* when |x| < tol = 1e-3 before t_end.

## Figure 6.2: the LMI controller of Example 6.1 on the pendulum

Thesis: "Simulation of the linearized inverted pendulum with initial
conditions (x, ẋ, θ, θ̇) = (0.1, −2, 0.2, −0.4)" (a converging response;
K = (54.3, 67.8, 445.8, 96.8) from its own LMI solution). Ours: K =
({', '.join(f'{k:.4g}' for k in K)}) (any feasible K is right, spec section 2),
on the linearisation (6.9)–(6.10) (`--linearised`) and on the nonlinear
pendulum (6.7)–(6.8), with V = xᵀPx of the LMI along the run:

{run_table(lin, (("max dV/dt", "max_Vdot"),), ("plant", "linearised (6.9)-(6.10)"))}
{run_table(non, (("max dV/dt", "max_Vdot"),), ("plant", "nonlinear (6.7)-(6.8)")).split(chr(10), 2)[2]}

Agrees: both converge from the thesis's initial state; on the linear plant
dV/dt stays negative (the LMI's claim); on the nonlinear pendulum too, from
this state. Initial angles θ(0) (all else 0) that the controller still
catches on the nonlinear pendulum, from {pb['basins'][0]['samples']} angles
drawn uniformly in [−1.5, 1.5] rad (seed 1, 20 s): {pb['basins'][0]['converged']}
converge, {pb['basins'][0]['diverged']} diverge, {pb['basins'][0]['slow']} are slow; the
caught angles are the interval from {caught_lo:.3f} to {caught_hi:.3f} rad
({inside} of the {len(conv_angles)} caught angles lie in it), every lost one
outside it. The linearised closed loop has a pole at {g(fast_pole)} s⁻¹ (the
eigenvalues at the equilibrium, `runs/state/pendulum_poles`): a stiff loop,
with max |u| ≈ 1000 at the start.
The thesis does not simulate the nonlinear loop.

![Figure 6.2, linearised](figures/state_fig6_2_linear.png)

![Figure 6.2 on the nonlinear pendulum](figures/state_fig6_2.png)

![initial angles caught](figures/state_pendulum_basin.png)

## Figures 6.3 and 6.4: Examples 6.2 and 6.3 without control

Thesis, Example 6.2: "two equilibria (0,0) and (2,0) ... The exceptional
trajectories turn out to be those that start with x₁ ≥ 2, x₂ = 0." Ours:

{eq_table(f63)}

{run_table(f63)}

Thesis, Example 6.3: "four equilibria (0,0), (2,0) and (3, ±√3) ... The
exceptional trajectories are the three unstable equilibria, the axis x₂ = 0,
x₁ ≥ 2 and the stable manifold of the equilibrium (2,0), that spirals out
from the equilibrium (3, ±√3)." Ours:

{eq_table(f64)}

{run_table(f64)}

Agrees: the equilibria and their number; (2, 0) does not converge, starts on
the axis beyond it escape (x₁' = x₁(x₁ − 2) blows up in finite time: the
runs stop at |x| > 1e6), every other start converges. In Example 6.3 (2, 0)
is a saddle (its stable manifold is the exceptional curve) and (3, ±√3) are
unstable foci: the "three unstable equilibria". In Example 6.2, (2, 0) is an
unstable node (both eigenvalues 2).

![Figure 6.3](figures/state_fig6_3.png)

![Figure 6.4](figures/state_fig6_4.png)

## Figure 6.5: Example 6.4 in closed loop

Thesis: a phase plot, "the solid curve is the trajectory with initial
conditions (5,−5)". Ours (G of (6.18) along the run must stay positive away
from 0):

{run_table(f65, (("min G", "min_G"),))}

{port65['trajectories']} trajectories from the boundary of [−6, 6]²:
{port65['converged']} converge within 40 s; the only equilibrium in the box is
the origin:

{eq_table(f65)}

Agrees, with a number the figure does not show: the linearised closed loop
has its slowest mode at {g(slow_eigs[0])} ± {g(abs(slow_eigs[1]))}i, a time
constant of {1 / abs(slow_eigs[0]):.2g} s, so the last decades of |x| take
most of the time (from (5, −5) to 1e-3 |x(0)| in {g(f65['runs'][0]['t_1e-3'])} s).

![Figure 6.5](figures/state_fig6_5.png)

## Figure 6.6: Example 6.5, the rigid body

Thesis: "Trajectory of the controlled rigid body with initial conditions
(ω, ψ) = (−1, 1, 0, −1, 2, −3)". Ours:

{run_table(f66, (("min G", "min_G"),))}

Agrees: it converges; G stays positive along the run.

![Figure 6.6](figures/state_fig6_6.png)

## Figure 7.1: Example 7.3, one controller for p ∈ [0.7, 1.3]

Thesis: "trajectories of the closed-loop system ... with initial conditions
(1,0) and for four different values for the parameter p, 0.7, 0.9, 1.1 and
1.3. It can be seen that all the trajectories converge to the origin." Ours:

{run_table(f71, (("min G", "min_G"),))}

Agrees: all four converge, G > 0 along each. The portrait at the box's
centre p = 1 (a second figure of the same run): {port71['trajectories']}
trajectories from the boundary of [−2, 2]², {port71['converged']} converge within 20 s.

![Figure 7.1](figures/state_fig7_1.png)

## The basin Monte Carlo: almost every initial state?

The density criterion promises convergence for almost every initial state
(Theorem 6) and, in Example 7.3, for every p in the box. Seeded samples
(seed 1), uniform in [−3, 3]²:

{BASIN_HEAD}
{basin_line(b64['basins'][0])}
{chr(10).join(basin_line(b) for b in b73['basins'])}

Example 6.4 over 40 s (above) and over 20 s:

{BASIN_HEAD}
{basin_line(b64s['basins'][0])}

No sample diverges. Over 20 s most are still *slow*: they have not reached
|x| < 1e-3 yet, because of the slow mode above, not because they fail to
converge; over 40 s every one has. The slowest initial states over 40 s:
{", ".join(xfmt(w["x0"]) + f" ({g(w['t_converge'])} s)" for w in b64['basins'][0]['worst'][:3])}
(`basin_01.csv` and `report.md` of the run have them all).

![basin of Example 6.4](figures/state_basin6_4.png)

![basin of Example 7.3 at p = 0.7](figures/state_basin7_3_p07.png)
""")
