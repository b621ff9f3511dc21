#!/usr/bin/python3
"""Peer of the basin benchmark (bench/state.sh): the same Monte Carlo as
`tfsim state --basin` written the way a Python user would, with SymPy for
the closed loop x' = f + g u(x) (lambdify to numpy) and classical RK4 with
a fixed step, vectorised over all samples at once. It integrates every
sample to t_end (no early stop) and counts |x(t_end)| < tol as converged.
usage: state_peer.py PROBLEM.json CONTROLLER.json SAMPLES T_END DT BOX_LO BOX_HI
prints one JSON line: {"samples", "converged", "seconds"}"""
import json, sys, time
import numpy as np
import sympy as sp

pb, man = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
N, t_end, dt, lo, hi = int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), float(sys.argv[7])
t0 = time.perf_counter()
xs = sp.symbols(pb["states"])
loc = dict(zip(pb["states"], xs))
ex = lambda s: sp.sympify(s, locals=loc)
a = ex(man["controller"]["a"])
u = [ex(c) / a for c in man["controller"]["c"]]
h = ex(pb.get("h", "1"))
F = [(ex(pb["f"][i]) + sum(ex(g) * uk for g, uk in zip(pb["g"][i], u))) / h for i in range(len(xs))]
f = sp.lambdify(xs, F, "numpy")
rng = np.random.default_rng(1)
x = rng.uniform(lo, hi, size=(len(xs), N))
def rhs(x):
    return np.array([np.broadcast_to(v, (N,)) for v in f(*x)])
for _ in range(int(round(t_end / dt))):
    k1 = rhs(x); k2 = rhs(x + dt / 2 * k1); k3 = rhs(x + dt / 2 * k2); k4 = rhs(x + dt * k3)
    x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
conv = int(np.sum(np.linalg.norm(x, axis=0) < 1e-3))
print(json.dumps({"samples": N, "converged": conv, "seconds": time.perf_counter() - t0}))
