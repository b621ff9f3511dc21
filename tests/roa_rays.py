#!/usr/bin/env python3
"""The best level of V for a two-state certificate, min{V(x) : V'(x) = 0, x != 0},
computed independently of tfgen along rays (spec region-of-attraction.md 2):
V' from the certificate's F and V by SymPy, its positive roots along 7200 rays by numpy.
Usage: roa_rays.py CERT.roa.json  -> prints 'ray_min gamma'."""
import json, sys
import numpy as np
import sympy as sp

c = json.load(open(sys.argv[1]))
x = sp.symbols(c["states"])
r, th = sp.symbols("r th")
F = [sp.sympify(s.replace("^", "**"), locals=dict(zip(c["states"], x))) for s in c["F"]]
V = sp.sympify(c["V"].replace("^", "**"), locals=dict(zip(c["states"], x)))
Vd = sp.expand(sum(sp.diff(V, xi) * Fi for xi, Fi in zip(x, F)))
ray = {x[0]: r * sp.cos(th), x[1]: r * sp.sin(th)}
pv = sp.Poly(sp.expand(Vd.subs(ray)), r)
coef = [sp.lambdify(th, cf, "numpy") for cf in pv.all_coeffs()]  # highest power first
Vr = sp.lambdify((r, th), V.subs(ray), "numpy")
best = np.inf
for t in np.linspace(0, 2 * np.pi, 7200, endpoint=False):
    cs = np.array([float(f(t)) for f in coef])
    while len(cs) > 1 and abs(cs[-1]) < 1e-14:  # the factor r^k of V' at 0
        cs = cs[:-1]
    for root in np.roots(cs):
        if abs(root.imag) < 1e-9 and root.real > 1e-9:
            best = min(best, float(Vr(root.real, t)))
print(best, float(sp.Rational(c["gamma"])))
