#!/usr/bin/python3
"""Independent check of a `tfsim state` run (issue 13): at seeded rows of
trajectory.csv, u must equal c(x)/a(x) from the controller's manifest and G
must equal (6.31) (b h div F - (alpha h grad b + b grad h) . F, F = f a + g c),
both evaluated here in SymPy from the problem file and the manifest alone;
and the trajectory must solve x' = (f + g u)/h: central differences of the
sampled states (Richardson, O(h^4)) against the vector field, to 1e-3 relative (x' reaches 100 at the start of Figure 6.5).
usage: state_peer.py PROBLEM.json CONTROLLER.json trajectory.csv [NAME=VALUE ...]
(the run's parameter values)"""
import csv, json, random, sys
import sympy as sp

pb, man = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
rows = list(csv.DictReader(open(sys.argv[3])))
xs = sp.symbols(pb["states"])
loc = dict(zip(pb["states"], xs))
for item in sys.argv[4:]:  # parameters: their values in this run, exactly
    name, value = item.split("=")
    loc[name] = sp.Rational(value)
ex = lambda s: sp.sympify(s, locals=loc)
f = [ex(s) for s in pb["f"]]
g = [[ex(s) for s in r] for r in pb["g"]]
h = ex(pb.get("h", "1"))
a = ex(man["controller"]["a"])
c = [ex(s) for s in man["controller"]["c"]]
b, alpha = ex(pb["density"]["b"]), sp.Rational(str(pb["density"]["alpha"]))
F = [f[i] * a + sum(g[i][k] * c[k] for k in range(len(c))) for i in range(len(xs))]
G = sp.expand(b * h * sum(sp.diff(F[i], xs[i]) for i in range(len(xs)))
              - sum((alpha * h * sp.diff(b, xs[i]) + b * sp.diff(h, xs[i])) * F[i] for i in range(len(xs))))
u = [sp.lambdify(xs, ck / a) for ck in c]
Gf = sp.lambdify(xs, G)
random.seed(1)
worst = 0.0
for row in random.sample(rows, min(25, len(rows))):
    x = [float(row[s]) for s in pb["states"]]
    for k, name in enumerate(pb["inputs"]):
        worst = max(worst, abs(u[k](*x) - float(row[name])) / max(1.0, abs(u[k](*x))))
    worst = max(worst, abs(Gf(*x) - float(row["G"])) / max(1e-300, abs(Gf(*x)), 1e-12 * (1 + sum(v * v for v in x))))
xdot = [sp.lambdify(xs, (f[i] + sum(g[i][k] * c[k] / a for k in range(len(c)))) / h) for i in range(len(xs))]
ode = 0.0
v = lambda k, name: float(rows[k][name])
for i in random.sample(range(2, len(rows) - 2), min(25, len(rows) - 4)):
    h = (v(i + 1, "t") - v(i - 1, "t")) / 2  # the sample grid is uniform inside
    x = [v(i, s) for s in pb["states"]]
    for j, name in enumerate(pb["states"]):
        d1 = (v(i + 1, name) - v(i - 1, name)) / (2 * h)
        d2 = (v(i + 2, name) - v(i - 2, name)) / (4 * h)
        fd = (4 * d1 - d2) / 3  # Richardson: O(h^4)
        ode = max(ode, abs(fd - xdot[j](*x)) / (1 + abs(xdot[j](*x))))
print(f"u, G: max relative difference {worst:.3g}; x' = f + g u: {ode:.3g}")
sys.exit(0 if worst < 1e-9 and ode < 1e-3 else 1)
