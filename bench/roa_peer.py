#!/usr/bin/python3
"""The peer of bench/roa.sh: the region-of-attraction programs of
shared/spec/region-of-attraction.md written the usual way, in SymPy +
cvxopt, no certificate: (R1) as `tfgen roa` has it; the V-s iteration in
the spec's s-form (tfgen's keeps (R1) with its d in the V step, a program
two degrees higher).

- Fixed V (section 2): maximise gamma such that
      (x'x)^d (V - gamma) + lambda(x) V'(x)   is SOS                      (R1)
  lambda free on the monomials of degree max(0, 2d - 2) .. 2d + deg V - deg V',
  d (default) the smallest d >= 1 with 2d + deg V >= deg V'; one solve.
- The V-s iteration (section 3) for --degree 4 or 6, in the s-form of
  section 3: from the quadratic V0 (A'P + PA = -I), shape q = V0 (--shape);
  alternate
    1. V fixed: the largest gamma with -(V' + eps x'x) + s1 (V - gamma) SOS,
       s1 = x'Sx SOS (bisection below the ray bound: V at the first zero of
       V' along 100 random rays); V <- V / gamma; the largest beta with
       (1 - V) - s2 (beta - q) SOS, s2 SOS (bisection); s1 again for V / 0.99
       (certified at level 1 with room, so that step 2 can move);
    2. s1, s2 fixed: V of the degree (monomials 2 .. degree) with
       -(V' + eps x'x) + s1 (V - 1) SOS, V - eps x'x SOS and
       (1 - V) - s2 (beta - q) SOS, maximising beta;
  until beta grows by less than 1e-3 (relative) or --iterations (default 10);
  the best iterate's gamma re-optimised by (R1) with d and d + 1 (the
  larger; with d = 1, (R1) can be below the s-form's level 1 for V of degree
  4 or 6).

- --form r1: the V-s iteration as `tfgen roa` does it (codegen/roa/iterate.cpp),
  on this peer's programs: (R1) maximised with V fixed, lambda at 0.98 gamma
  (the largest margin) and V scaled to that level; beta maximised in (x'x)^k (q - beta) - mu (1 - V) SOS (k = degree
  / 2, mu a free polynomial) and mu at 0.98 beta; then V and beta with lambda,
  mu fixed: (x'x)^d (V - 1) + lambda V' SOS (d one more than the degrees need),
  the beta constraint, V - eps sum_k (x'x)^k SOS, -(quadratic part of V') - eps
  x'x SOS; tfgen's stopping rule (two rounds in a row without a relative gain of
  1e-3, the best iterate kept). The same programs, in SymPy + cvxopt.

The Gram bases are complete (every monomial of the degrees, no Newton
polytope); the coefficient matching is built from SymPy polynomials.
Closed loop: the problem file (convex-synthesis.md section 7) without inputs,
or u = K x from a `tfgen lmi` manifest (--controller NAME.json, its K_exact;
V by default its P, else the quadratic V0 of A'P + PA = -I).
Parameters are not handled (no Putinar multipliers): exit 2.

Usage: roa_peer.py FILE.json [--controller NAME.json] [--V EXPR] [--d D]
                   [--degree 2|4|6] [--iterations N] [--shape Q] [--form s|r1]
prints one JSON line {"name", "n", "degree", "d", "gamma", "gamma_sform", "beta",
"iterations", "solves", "V", "status", "import_s", "setup_s", "solve_s", "total_s"}.
"""
import argparse, itertools, json, math, os, sys, time

t0 = time.time()
import sympy as sp
from cvxopt import matrix, spmatrix, solvers
import numpy as np

t_import = time.time() - t0
solvers.options.update({"show_progress": False, "abstol": 1e-8, "reltol": 1e-8, "feastol": 1e-8, "maxiters": 200})
EPS = 1e-6
BACKOFF = 0.99  # step 1 scales V by 0.99 gamma: (R1) strictly feasible at level 1
clock = {"solve": 0.0, "solves": 0}


# --- polynomials as {exponent tuple: float} -------------------------------------------------
def monomials(n, lo, hi):
    out = []
    for d in range(lo, hi + 1):
        for c in itertools.combinations_with_replacement(range(n), d):
            e = [0] * n
            for i in c:
                e[i] += 1
            out.append(tuple(e))
    return out


def pdict(expr, X):
    return {m: float(c) for m, c in sp.Poly(sp.expand(expr), *X).terms() if c != 0}


def pmul(a, b):
    out = {}
    for ma, ca in a.items():
        for mb, cb in b.items():
            m = tuple(x + y for x, y in zip(ma, mb))
            out[m] = out.get(m, 0.0) + ca * cb
    return out


def padd(a, b, s=1.0):
    out = dict(a)
    for m, c in b.items():
        out[m] = out.get(m, 0.0) + s * c
    return out


def deg(p):
    return max((sum(m) for m, c in p.items() if abs(c) > 0), default=0)


def norm_power(n, d):
    sq = {tuple(2 if k == i else 0 for k in range(n)): 1.0 for i in range(n)}
    out = {tuple([0] * n): 1.0}
    for _ in range(d):
        out = pmul(out, sq)
    return out


# --- an SOS program: free scalars, PSD Gram matrices, polynomial identities -----------------
class Program:
    def __init__(self):
        self.nfree, self.grams, self.cons = 0, [], []

    def free(self, k):
        self.nfree += k
        return list(range(self.nfree - k, self.nfree))

    def gram(self, basis):
        self.grams.append(basis)
        return len(self.grams) - 1

    def identity(self, terms, grams):
        """sum of var * poly (var None: a constant poly) + sum of mult * z'Gz = 0, coefficient-wise."""
        self.cons.append((terms, grams))

    def solve(self, cost):
        """minimise sum cost[var] var: the free values and the Gram matrices, or None."""
        pairs = [[(i, j) for i in range(len(b)) for j in range(i, len(b))] for b in self.grams]
        offs, nv = [], self.nfree
        for p in pairs:
            offs.append(nv)
            nv += len(p)
        rows = []
        for terms, grams in self.cons:
            r = {}
            for var, poly in terms:
                for m, c in poly.items():
                    e = r.setdefault(m, [0.0, {}])
                    if var is None:
                        e[0] += c
                    else:
                        e[1][var] = e[1].get(var, 0.0) + c
            for g, mult in grams:
                b = self.grams[g]
                for k, (i, j) in enumerate(pairs[g]):
                    zz = tuple(x + y for x, y in zip(b[i], b[j]))
                    for m, c in mult.items():
                        mm = tuple(x + y for x, y in zip(zz, m))
                        e = r.setdefault(mm, [0.0, {}])
                        e[1][offs[g] + k] = e[1].get(offs[g] + k, 0.0) + c * (1.0 if i == j else 2.0)
            rows += [r[m] for m in sorted(r)]
        # drop empty rows (infeasible when their constant is not 0) and dependent rows of free variables alone
        keep, dense = [], []
        for const, coefs in rows:
            coefs = {k: v for k, v in coefs.items() if v != 0}
            if not coefs:
                if abs(const) > 1e-9:
                    return None
                continue
            if all(k < self.nfree for k in coefs):
                v = np.zeros(self.nfree)
                for k, c in coefs.items():
                    v[k] = c
                if dense and np.linalg.matrix_rank(np.array(dense + [v])) == len(dense):
                    continue
                dense.append(v)
            keep.append((const, coefs))
        I, J, V = [], [], []
        for r, (const, coefs) in enumerate(keep):
            for k, v in coefs.items():
                I.append(r), J.append(k), V.append(v)
        A = spmatrix(V, I, J, (len(keep), nv))
        b = matrix([-const for const, _ in keep])
        Gs, hs = [], []
        for g, p in enumerate(pairs):
            nz = len(self.grams[g])
            SI, SJ, SV = [], [], []
            for k, (i, j) in enumerate(p):
                for a, c in {(i, j), (j, i)}:
                    SI.append(a * nz + c), SJ.append(offs[g] + k), SV.append(-1.0)
            Gs.append(spmatrix(SV, SI, SJ, (nz * nz, nv)))
            hs.append(matrix(0.0, (nz, nz)))
        c = matrix([float(cost.get(k, 0.0)) for k in range(nv)])
        t = time.time()
        try:
            sol = solvers.sdp(c, Gs=Gs, hs=hs, A=A, b=b)
        except (ValueError, ArithmeticError) as e:
            if os.environ.get("ROA_PEER_DEBUG"): print("sdp exception:", e, file=sys.stderr)
            sol = {"status": "failed", "x": None}
        clock["solve"] += time.time() - t
        clock["solves"] += 1
        if os.environ.get("ROA_PEER_DEBUG"):
            print("sdp:", sol["status"], sol.get("primal infeasibility"), sol.get("relative gap"), file=sys.stderr)
        # cvxopt's "unknown" (stopped on numerical trouble) is taken when its point is feasible and near optimal
        near = sol["status"] == "unknown" and sol["x"] is not None and (sol.get("primal infeasibility") or 1) < 1e-6 \
            and abs(sol.get("relative gap") or 1) < 1e-4
        if sol["x"] is None or not (sol["status"] == "optimal" or near):
            return None
        x = sol["x"]
        mats = []
        for g, p in enumerate(pairs):
            nz = len(self.grams[g])
            M = np.zeros((nz, nz))
            for k, (i, j) in enumerate(p):
                M[i, j] = M[j, i] = x[offs[g] + k]
            mats.append(M)
        return [x[k] for k in range(self.nfree)], mats


def gram_poly(basis, M):
    out = {}
    for i, bi in enumerate(basis):
        for j, bj in enumerate(basis):
            if M[i, j] != 0:
                m = tuple(x + y for x, y in zip(bi, bj))
                out[m] = out.get(m, 0.0) + M[i, j]
    return out


# --- the closed loop --------------------------------------------------------------------------
def closed_loop(path, controller):
    pr = json.load(open(path))
    if pr.get("parameters"):
        print(json.dumps({"name": pr["name"], "status": "parameters: the peer has no Putinar multipliers"}))
        sys.exit(2)
    X = sp.symbols(pr["states"])
    loc = {str(s): s for s in X}
    ex = lambda t: sp.sympify(str(t).replace("^", "**"), locals=loc)
    F = [ex(t) for t in pr["f"]]
    if pr.get("inputs"):
        if not controller:
            sys.exit(f"{path}: inputs: give --controller NAME.json (a tfgen lmi manifest)")
        K = [[sp.Rational(v) for v in row] for row in json.load(open(controller))["controller"]["K_exact"]]
        u = [sum(K[k][i] * X[i] for i in range(len(X))) for k in range(len(K))]
        F = [F[i] + sum(ex(pr["g"][i][k]) * u[k] for k in range(len(u))) for i in range(len(X))]
    F = [sp.expand(f) for f in F]  # h > 0: the sign of V' is the numerator's
    if not all(f.is_polynomial(*X) for f in F):
        sys.exit(f"{path}: f: not polynomial (SOS needs a polynomial closed loop)")
    return pr["name"], X, F


def manifest_V(X, controller):
    """The LMI's V = x'Px of a tfgen lmi manifest (its P, decimals read exactly), or None."""
    P = json.load(open(controller)).get("lyapunov", {}).get("P") if controller else None
    if not P:
        return None
    return sp.expand(sum(sp.Rational(repr(P[i][j])) * X[i] * X[j] for i in range(len(X)) for j in range(len(X))))


def lyapunov_V(X, F):
    n = len(X)
    A = sp.Matrix([[sp.diff(f, x).subs({y: 0 for y in X}) for x in X] for f in F])
    ps = sp.symbols(f"p0:{n * (n + 1) // 2}")
    it = iter(ps)
    P = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            P[i, j] = P[j, i] = next(it)
    P = P.subs(sp.solve(list(A.T * P + P * A + sp.eye(n)), ps))
    x = sp.Matrix(X)
    return sp.expand((x.T * P * x)[0])


def vdot(V, X, F):
    return pdict(sum(sp.diff(V, x) * f for x, f in zip(X, F)), X)


def default_d(degV, degVd):
    d = 1
    while 2 * d + degV < degVd:
        d += 1
    return d


# --- (R1) with V fixed --------------------------------------------------------------------------
def r1_shape(n, degV, degVd, d):
    top = 2 * d + degV
    dl = top - degVd
    if dl < 0:
        sys.exit(f"--d {d}: (x'x)^d (V - gamma) has degree {top} below deg V' = {degVd}")
    lo_l = max(0, min(2 * d - 2, dl))
    lam = monomials(n, lo_l, dl)
    basis = monomials(n, min(2 * d, lo_l + 2) // 2, top // 2)
    return lam, basis


def level(Vp, Vdp, n, d, at=None):
    """(R1) for V (dict): max gamma; or, gamma fixed at `at`, the lambda of the largest margin
    (tfgen's interior solve, --form r1). (gamma, lambda dict) or None."""
    lam, basis = r1_shape(n, deg(Vp), deg(Vdp), d)
    pr = Program()
    g = pr.free(1)[0] if at is None else None
    ls = pr.free(len(lam))
    N = norm_power(n, d)
    terms = [(None, pmul(N, Vp)), (g, {m: -c for m, c in N.items()})] if at is None else [(None, padd(pmul(N, Vp), N, -at))]
    terms += [(v, pmul({m: 1.0}, Vdp)) for v, m in zip(ls, lam)]
    t = None if at is None else with_margin(pr, terms, basis)
    pr.identity(terms, [(pr.gram(basis), {tuple([0] * n): -1.0})])
    out = pr.solve({g: -1.0} if at is None else {t: -1.0})
    if out is None:
        return None
    x, _ = out
    return (x[g] if at is None else at), {m: x[v] for v, m in zip(ls, lam)}


# --- the V-s iteration ----------------------------------------------------------------------------
def beta_feasible(Vp, q, n, beta, degV):
    """(1 - V) - s2 (beta - q) SOS with s2 SOS, s2 of the degree step 2 needs: degV (the target) - 2."""
    pr = Program()
    b2 = monomials(n, 0, (degV - 2) // 2)
    s2 = pr.gram(b2)
    one = {tuple([0] * n): 1.0}
    pr.identity([(None, padd(one, Vp, -1.0))],
                [(s2, padd({m: -beta * c for m, c in one.items()}, q)), (pr.gram(monomials(n, 0, degV // 2)), {tuple([0] * n): -1.0})])
    out = pr.solve({})
    return None if out is None else gram_poly(b2, out[1][0])


def largest_beta(Vp, q, n, degV, X):
    """the largest beta of step 1 by bisection: (beta, s2) or None."""
    hi = math.inf
    rng = np.random.default_rng(1)
    for _ in range(400):  # an upper bound: q on {V = 1} along random rays (V(r u) grows with r near 0)
        u = rng.normal(size=n)
        u /= np.linalg.norm(u)
        ev = lambda p, r: sum(c * np.prod((r * u) ** np.array(m)) for m, c in p.items())
        r0, r1 = 0.0, 1.0
        while ev(Vp, r1) < 1 and r1 < 1e3:
            r0, r1 = r1, 2 * r1
        for _ in range(40):
            rm = (r0 + r1) / 2
            r0, r1 = (rm, r1) if ev(Vp, rm) < 1 else (r0, rm)
        hi = min(hi, ev(q, r1))
    lo, best = 0.0, None
    for _ in range(40):
        if hi - lo <= 1e-3 * hi:
            break
        mid = (lo + hi) / 2
        s2 = beta_feasible(Vp, q, n, mid, degV)
        if s2 is None:
            hi = mid
        else:
            lo, best = mid, s2
    if best is None:
        return None
    slack = beta_feasible(Vp, q, n, BACKOFF * lo, degV)  # s2 with room: step 2 can move
    return lo, slack if slack is not None else best


def eps_sq(n, eps=EPS):
    return {tuple(2 if k == i else 0 for k in range(n)): eps for i in range(n)}


def sform(Vp, Vdp, n, gamma):
    """-(V' + eps x'x) + s1 (V - gamma) SOS with s1 = x'Sx SOS: s1, or None."""
    pr = Program()
    b1, zero = monomials(n, 1, 1), tuple([0] * n)
    S = pr.gram(b1)
    top = max(deg(Vdp), deg(Vp) + 2)
    pr.identity([(None, {m: -c for m, c in padd(Vdp, eps_sq(n)).items()})],
                [(S, padd(Vp, {zero: -gamma})), (pr.gram(monomials(n, 1, top // 2)), {zero: -1.0})])
    out = pr.solve({})
    return None if out is None else gram_poly(b1, out[1][0])


def peval(p, P):
    E, c = np.array(list(p.keys())), np.array(list(p.values()))
    return np.prod(P[:, None, :] ** E[None, :, :], axis=2) @ c


def ray_bound(Vp, Vdp, n, rng):
    """an upper bound on min{V : V' = 0, x != 0}: V at the first zero of V' along 100 random rays."""
    U = rng.normal(size=(100, n))
    U /= np.linalg.norm(U, axis=1)[:, None]
    r = np.geomspace(1e-3, 1e2, 200)
    P = (U[:, None, :] * r[None, :, None]).reshape(-1, n)
    vd, v = peval(Vdp, P).reshape(100, 200), peval(Vp, P).reshape(100, 200)
    hits = [v[k, np.argmax(vd[k] >= 0)] for k in range(100) if (vd[k] >= 0).any()]
    return min(hits) if hits else 1e6


def largest_gamma(Vp, Vdp, n, hi):
    """the largest level of the s-form by bisection in (0, hi]: gamma, or None."""
    lo, best = 0.0, None
    for _ in range(40):
        if best is not None and hi - lo <= 1e-3 * hi:
            break
        mid = (lo + hi) / 2
        if sform(Vp, Vdp, n, mid) is None:
            hi = mid
        else:
            lo, best = mid, mid
        if hi < 1e-9:
            break
    return best


def search_V(n, degV, s1, s2, q, X, F):
    """step 2, s1 and s2 fixed: V of degree degV and beta, or None."""
    Vm = monomials(n, 2, degV)
    grads = [vdot(sp.Mul(*[x ** e for x, e in zip(X, m)]), X, F) for m in Vm]
    pr = Program()
    vs, beta = pr.free(len(Vm)), pr.free(1)[0]
    zero = tuple([0] * n)
    one, eps = {zero: 1.0}, eps_sq(n)
    top = max(max(deg(g) for g in grads), degV + 2)
    # -(grad V . F + eps x'x) + s1 (V - 1) SOS
    pr.identity([(v, padd(pmul(s1, {m: 1.0}), g, -1.0)) for v, m, g in zip(vs, Vm, grads)] +
                [(None, padd({m: -c for m, c in eps.items()}, s1, -1.0))], [(pr.gram(monomials(n, 1, top // 2)), {zero: -1.0})])
    # V - eps x'x SOS
    pr.identity([(v, {m: 1.0}) for v, m in zip(vs, Vm)] + [(None, {m: -c for m, c in eps.items()})],
                [(pr.gram(monomials(n, 1, degV // 2)), {zero: -1.0})])
    # (1 - V) - s2 (beta - q) SOS
    pr.identity([(None, padd(one, pmul(s2, q)))] + [(v, {m: -1.0}) for v, m in zip(vs, Vm)] +
                [(beta, {m: -c for m, c in s2.items()})], [(pr.gram(monomials(n, 0, degV // 2)), {zero: -1.0})])
    out = pr.solve({beta: -1.0})
    if out is None:
        return None
    x, _ = out
    return {m: x[v] for v, m in zip(vs, Vm)}, x[beta]


def to_expr(p, X):
    return sum(sp.Float(c, 12) * sp.Mul(*[x ** e for x, e in zip(X, m)]) for m, c in sorted(p.items()) if abs(c) > 1e-12)


def debug(text):
    if os.environ.get("ROA_PEER_DEBUG"):
        print(text, file=sys.stderr)


def iterate(X, F, V0, q, degree, iterations):
    """the best iterate (V at level 1 of the s-form, beta), the iterations run."""
    n, rng = len(X), np.random.default_rng(1)
    Vp, best, prev, its = pdict(V0, X), None, None, 0
    for its in range(1, iterations + 1):
        Vdp = vdot(to_expr(Vp, X), X, F)
        gamma = largest_gamma(Vp, Vdp, n, ray_bound(Vp, Vdp, n, rng))
        if gamma is None:
            break
        Vp = {m: c / gamma for m, c in Vp.items()}
        b = largest_beta(Vp, q, n, degree, X)
        if b is None:
            break
        beta, s2 = b
        debug(f"iteration {its}: gamma {gamma:.6g}, beta {beta:.6g}")
        if best is None or beta > best[1]:
            best = (Vp, beta)
        if prev is not None and beta < prev * (1 + 1e-3):
            break
        prev = beta
        Vb = {m: c / BACKOFF for m, c in Vp.items()}  # certified at level 1 / 0.99: s1 at level 1 has room
        s1 = sform(Vb, vdot(to_expr(Vb, X), X, F), n, 1.0)
        step = None if s1 is None else search_V(n, degree, s1, s2, q, X, F)
        if step is None:
            break
        debug(f"  step 2: beta {step[1]:.6g}")
        big = max(abs(c) for c in step[0].values())
        Vp = {m: c for m, c in step[0].items() if abs(c) > 1e-7 * big}  # the solver's zeros
    return best, its


# --- the V-s iteration in tfgen's formulation (--form r1): (R1) in both steps ---------------------
EPS_R1 = 1e-7  # tfgen's eps of V - eps sum_k (x'x)^k and -V'_2 - eps x'x
BACK = 2e-2    # tfgen's back-off: lambda and mu taken at 0.98 of the optimal gamma and beta


def neg(p):
    return {m: -c for m, c in p.items()}


def with_margin(pr, terms, basis):
    """as tfgen's interior solves: p - t z'z = z'Qz (Q >= 0), 0 <= t <= 1, t to be maximised;
    appends -t z'z to the identity's terms and adds t + s = 1 (s >= 0); returns t."""
    t = pr.free(1)[0]
    zero = tuple([0] * len(basis[0]))
    terms.append((t, {tuple(2 * e for e in b): -1.0 for b in basis}))
    pr.identity([(t, {zero: 1.0}), (None, {zero: -1.0})], [(pr.gram([zero]), {zero: 1.0})])
    return t


def beta_r1(Vp, q, n, degree, beta=None):
    """(x'x)^k (q - beta) - mu (1 - V) SOS, k = degree / 2, mu free on the monomials of degree
    2 .. max(2, 2k + 2 - degree): max beta (beta None) or mu at the given beta; (beta, mu) or None."""
    k = degree // 2
    mm = monomials(n, 2, max(2, 2 * k + 2 - degree))
    S, one = norm_power(n, k), {tuple([0] * n): 1.0}
    pr = Program()
    mus = pr.free(len(mm))
    b = None if beta is not None else pr.free(1)[0]
    terms = [(None, pmul(S, q) if beta is None else padd(pmul(S, q), S, -beta))]
    terms += [(v, neg(pmul({m: 1.0}, padd(one, Vp, -1.0)))) for v, m in zip(mus, mm)]
    if b is not None:
        terms.append((b, neg(S)))
    basis = monomials(n, 1, max(2 * k + 2, deg(Vp) + 2) // 2)
    t = with_margin(pr, terms, basis) if b is None else None  # mu at a fixed beta: the interior one
    pr.identity(terms, [(pr.gram(basis), {tuple([0] * n): -1.0})])
    out = pr.solve({t: -1.0} if b is None else {b: -1.0})
    if out is None:
        return None
    x = out[0]
    return (beta if b is None else x[b]), {m: x[v] for v, m in zip(mus, mm)}


def vstep_r1(n, degree, d, lam, mu, q, X, F):
    """lambda, mu fixed: V of the degree and beta, maximising beta, with
    (x'x)^d (V - 1) + lambda V' SOS, (x'x)^k (q - beta) - mu (1 - V) SOS,
    V - eps sum_k (x'x)^k SOS, -(quadratic part of V') - eps x'x SOS."""
    Vm = monomials(n, 2, degree)
    grads = [vdot(sp.Mul(*[x ** e for x, e in zip(X, m)]), X, F) for m in Vm]
    k, zero = degree // 2, tuple([0] * n)
    N, S = norm_power(n, d), norm_power(n, k)
    pr = Program()
    vs, beta = pr.free(len(Vm)), pr.free(1)[0]
    top1 = max(2 * d + degree, deg(lam) + max(deg(g) for g in grads))
    low1 = min(2 * d, min(sum(m) for m in lam) + 2)  # the lowest degree: no square below it (a zero block)
    pr.identity([(v, padd(pmul(N, {m: 1.0}), pmul(lam, g))) for v, m, g in zip(vs, Vm, grads)] + [(None, neg(N))],
                [(pr.gram(monomials(n, low1 // 2, top1 // 2)), {zero: -1.0})])
    pr.identity([(None, padd(pmul(S, q), mu, -1.0)), (beta, neg(S))] + [(v, pmul(mu, {m: 1.0})) for v, m in zip(vs, Vm)],
                [(pr.gram(monomials(n, 1, (degree + 2) // 2)), {zero: -1.0})])
    floor = {}
    for j in range(1, k + 1):
        floor = padd(floor, norm_power(n, j), EPS_R1)
    pr.identity([(v, {m: 1.0}) for v, m in zip(vs, Vm)] + [(None, neg(floor))],
                [(pr.gram(monomials(n, 1, degree // 2)), {zero: -1.0})])
    quad = lambda g: {m: c for m, c in g.items() if sum(m) == 2}
    pr.identity([(v, neg(quad(g))) for v, g in zip(vs, grads)] + [(None, neg(eps_sq(n, EPS_R1)))],
                [(pr.gram(monomials(n, 1, 1)), {zero: -1.0})])
    out = pr.solve({beta: -1.0})
    if out is None:
        return None
    x = out[0]
    return {m: x[v] for v, m in zip(vs, Vm)}, x[beta]


def looser(f, *args):
    """f(*args) again with cvxopt's tolerances at 1e-7 (cvxopt stops short on some (R1) programs at 1e-8)."""
    keep = {k: solvers.options[k] for k in ("abstol", "reltol", "feastol")}
    solvers.options.update({k: 1e-7 for k in keep})
    try:
        return f(*args)
    finally:
        solvers.options.update(keep)


def iterate_r1(X, F, V0, q, degree, iterations):
    """tfgen's V-s iteration (codegen/roa/iterate.cpp) on this peer's programs: each round (R1)
    maximised with V fixed (d: the default for V0, then one more than the degrees need), lambda at
    0.98 gamma, V <- V / gamma, beta maximised and mu at 0.98 beta, then the V step; two rounds in
    a row without a relative gain of 1e-3 stop it; the best iterate is kept. (best, rounds)."""
    n = len(X)
    Vt = sum(sp.Mul(*[x ** e for x, e in zip(X, m)]) for m in monomials(n, 2, degree))
    dT = default_d(degree, deg(vdot(Vt, X, F))) + 1
    Vp, best, last, stale, rounds = pdict(V0, X), None, None, 0, 0
    for it in range(iterations):
        Vdp = vdot(to_expr(Vp, X), X, F)
        d = default_d(deg(Vp), deg(Vdp)) if it == 0 else dT
        r = level(Vp, Vdp, n, d) or looser(level, Vp, Vdp, n, d)
        if r is None and it > 0:
            r = (1.0, None)  # as tfgen when the solver stalls here: the V step's own level 1, certified by it
        if r is None or not r[0] > 0:
            break
        inner = level(Vp, Vdp, n, d, at=r[0] * (1 - BACK))  # V certified at 0.98 gamma with room
        if inner is None and r[1] is None:
            break
        gamma, lam = inner or r  # no interior lambda: the optimum's
        Vp = {m: c / gamma for m, c in Vp.items()}  # lambda still holds: V' scales with V
        b = beta_r1(Vp, q, n, degree)
        if b is None:
            break
        mu = beta_r1(Vp, q, n, degree, b[0] * (1 - BACK))
        beta, mu = b[0], (mu or b)[1]
        rounds += 1
        debug(f"r1 round {it + 1}: gamma {gamma:.6g}, beta {beta:.6g}")
        if best is None or beta > best[1]:
            best = (Vp, beta)
        stale = stale + 1 if last is not None and beta < last * (1 + 1e-3) else 0
        if stale >= 2:
            break
        last = beta
        if it == 0 and d != dT:
            lam = pmul(lam, norm_power(n, dT - d))
        step = vstep_r1(n, degree, dT, lam, mu, q, X, F)
        if step is None:
            break
        big = max(abs(c) for c in step[0].values())
        Vp = {m: c for m, c in step[0].items() if abs(c) > 1e-7 * big}  # the solver's zeros, as in iterate()
    return best, rounds


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("problem")
    ap.add_argument("--controller")
    ap.add_argument("--V")
    ap.add_argument("--d", type=int, default=0)
    ap.add_argument("--degree", type=int, default=2, choices=[2, 4, 6])
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--shape", help="q of the V-s iteration (default V0)")
    ap.add_argument("--form", choices=["s", "r1"], default="s",
                    help="the V-s iteration: the spec's s-form (default) or tfgen's (R1) form")
    a = ap.parse_args()
    name, X, F = closed_loop(a.problem, a.controller)
    n = len(X)
    V0 = sp.expand(sp.sympify(a.V.replace("^", "**"), locals={str(x): x for x in X})) if a.V else \
        manifest_V(X, a.controller) or lyapunov_V(X, F)
    t1 = time.time()
    out = {"name": name, "n": n, "degree": a.degree, "form": a.form, "status": "ok", "beta": None, "iterations": 0}
    if a.degree == 2:
        Vp = pdict(V0, X)
        Vdp = vdot(V0, X, F)
        d = a.d or default_d(deg(Vp), deg(Vdp))
        r = level(Vp, Vdp, n, d)
        out.update({"d": d, "gamma": r[0] if r else None, "V": str(V0).replace("**", "^")})
        if r is None:
            out["status"] = "no level found"
    else:
        q = pdict(sp.sympify(a.shape.replace("^", "**"), locals={str(x): x for x in X}) if a.shape else V0, X)
        best, its = (iterate_r1 if a.form == "r1" else iterate)(X, F, V0, q, a.degree, a.iterations)
        out["iterations"] = its
        if best is None:
            out.update({"status": "the iteration found no certified V", "gamma": None, "d": a.d})
        else:
            Vp, beta = best  # V at level 1 of the s-form; its gamma re-optimised by (R1), d and d + 1
            Vdp = vdot(to_expr(Vp, X), X, F)
            d = a.d or default_d(deg(Vp), deg(Vdp))
            r = [(g[0], dd) for dd in (d, d + 1) for g in [level(Vp, Vdp, n, dd)] if g]
            g, d = max(r) if r else (None, d)
            out.update({"d": d, "gamma": g, "gamma_sform": 1.0, "beta": beta,
                        "V": str(to_expr(Vp, X)).replace("**", "^")})
    t2 = time.time()
    out.update({"solves": clock["solves"], "import_s": t_import, "setup_s": t1 - t0 + (t2 - t1 - clock["solve"]),
                "solve_s": clock["solve"], "total_s": t2 - t0})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
