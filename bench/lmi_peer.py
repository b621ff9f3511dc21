#!/usr/bin/env python3
"""The SDPs of tfgen lmi (docs/convex.md "LMI designs") written in SymPy +
cvxopt, end to end: read the problem file, linearise f, g at 0 with SymPy,
build the same blocks (time scaled by sigma, margins 1e-7, min-gain's caps
Q <= c I and its two gain blocks in tfgen's order, until one solves) and
solve with cvxopt. Prints "OBJECTIVE SECONDS ||K||".
Usage: lmi_peer.py FILE OBJECTIVE [DECAY]"""
import json, sys, time
t0 = time.perf_counter()
import numpy as np, sympy as sp
from cvxopt import matrix, solvers
solvers.options["show_progress"] = False

path, objective = sys.argv[1], sys.argv[2]
lam = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
d = json.load(open(path))
xs = sp.symbols(d["states"])
loc = {s.name: s for s in xs}
f = [sp.sympify(e.replace("^", "**"), locals=loc) for e in d["f"]]
g = [[sp.sympify(e.replace("^", "**"), locals=loc) for e in row] for row in d["g"]]
at = {s: 0 for s in xs}
A = np.array([[float(sp.diff(fi, xj).subs(at)) for xj in xs] for fi in f])
B = np.array([[float(e.subs(at)) for e in row] for row in g])
n, m = B.shape
perf = d.get("performance")
sigma = max(1.0, lam + np.linalg.norm(A) + np.linalg.norm(B))
As, Bs = A / sigma, B / sigma
eps = 1e-7
nz = len(perf["C"]) if perf else 0
Bw = np.array(perf["Bw"], float) / sigma if perf else None
C = np.array(perf["C"], float) if perf else None
D = np.array(perf["D"], float) if perf else None
nw = Bw.shape[1] if perf else 0

# variables: Q (upper), L, one scalar (kappa / gamma), W (upper, h2)
nq, nl = n * (n + 1) // 2, m * n
ns = 0 if objective == "h2" else 1
nW = nz * (nz + 1) // 2 if objective == "h2" else 0
nv = nq + nl + ns + nW
def unpack(y):
    Q = np.zeros((n, n)); k = 0
    for i in range(n):
        for j in range(i, n): Q[i, j] = Q[j, i] = y[k]; k += 1
    L = y[k:k + nl].reshape(m, n); k += nl
    s = y[k:k + ns]; k += ns
    W = np.zeros((nz, nz))
    if nW:
        for i in range(nz):
            for j in range(i, nz): W[i, j] = W[j, i] = y[k]; k += 1
    return Q, L, s, W
I = np.eye
blocks = []  # F(Q, L, s, W) >= 0, affine
M = lambda Q, L: As @ Q + Bs @ L
blocks.append(lambda Q, L, s, W: -(M(Q, L) + M(Q, L).T + 2 * lam / sigma * Q) - eps * I(n))
tries = [None]  # min-gain: tfgen's sequence, (gain block, cap) until one solves
if objective == "min-gain":
    blocks.append(lambda Q, L, s, W: Q - I(n))
    order = (True, False) if lam > 0 else (False, True)  # K Q K' <= kappa I first with a decay
    tries = [(kqk, cap) for kqk in order for cap in (1e3, 1e6, 1e9)]
    obj = lambda Q, L, s, W: s[0]
elif objective == "h2":
    blocks.append(lambda Q, L, s, W: Q - eps * I(n))
    blocks.append(lambda Q, L, s, W: -(M(Q, L) + M(Q, L).T + Bw @ Bw.T) - eps * I(n))
    blocks.append(lambda Q, L, s, W: np.block([[W, C @ Q + D @ L], [(C @ Q + D @ L).T, Q]]))
    obj = lambda Q, L, s, W: np.trace(W)
else:  # hinf
    blocks.append(lambda Q, L, s, W: Q - eps * I(n))
    def hinf(Q, L, s, W):
        Z = C @ Q + D @ L
        X = np.block([[M(Q, L) + M(Q, L).T, Bw, Z.T], [Bw.T, -s[0] * I(nw), np.zeros((nw, nz))],
                      [Z, np.zeros((nz, nw)), -s[0] * I(nz)]])
        return -X - eps * I(X.shape[0])
    blocks.append(hinf)
    obj = lambda Q, L, s, W: s[0]
def solve(blocks):
    y0 = np.zeros(nv)
    F0 = [b(*unpack(y0)) for b in blocks]
    cvec = np.zeros(nv); Gs = [np.zeros((F.size, nv)) for F in F0]
    for i in range(nv):
        e = np.zeros(nv); e[i] = 1
        v = unpack(e)
        cvec[i] = obj(*v)
        for k, b in enumerate(blocks):
            Gs[k][:, i] = -(b(*v) - F0[k]).flatten(order="F")
    return solvers.sdp(matrix(cvec), Gs=[matrix(G) for G in Gs], hs=[matrix(F) for F in F0])
for t in tries:
    extra = []
    if t is not None:  # Q <= cap I and the gain block
        kqk, cap = t
        extra = [lambda Q, L, s, W, cap=cap: cap * I(n) - Q,  # kqk: [[kappa I, L], [L', Q]], else [[kappa I, L], [L', I]]
                 lambda Q, L, s, W, kqk=kqk: np.block([[s[0] * I(m), L], [L.T, Q if kqk else I(n)]])]
    sol = solve(blocks + extra)
    if sol["status"] == "optimal": break
if sol["x"] is None:
    print(objective, f"{time.perf_counter() - t0:.3f}", "none", sol["status"]); sys.exit(0)
Q, L, s, W = unpack(np.array(sol["x"]).flatten())
K = L @ np.linalg.inv(Q)
print(objective, f"{time.perf_counter() - t0:.3f}", f"{np.linalg.norm(K, 2):.6g}", sol["status"])
