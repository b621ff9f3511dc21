#!/usr/bin/python3
"""A scalable family for bench/roa.sh: n states coupled in a ring,
    x_i' = -x_i + x_{i+1} / 2 + x_i^2 x_{i+1}      (x_{n+1} = x_1),
linearisation -I + C/2 (C the cyclic shift: eigenvalues -1 + w/2, |w| = 1,
Hurwitz); the cubic terms bound the region of attraction (on x_i = t for
every i: t' = -t/2 + t^3, so |t| < 1/sqrt 2). Usage: roa_family.py N > FILE.json"""
import json, sys

n = int(sys.argv[1])
x = [f"x{i + 1}" for i in range(n)]
f = [f"-{x[i]} + 1/2*{x[(i + 1) % n]} + {x[i]}^2*{x[(i + 1) % n]}" for i in range(n)]
print(json.dumps({"name": f"ring{n}", "states": x, "f": f}, indent=2))
