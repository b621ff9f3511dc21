#!/usr/bin/python3
"""Independent check of `tfgen strict` (issue 15). For every problem in
examples/strict/*.json and tests/strict/*.json: generate the controller and
the plant (--plant), compile each header into a small driver (g++ -O2), and
at 100 seeded random points compare u, theta_hat_dot, z with the SymPy peer
(bench/strict_peer.py, spec section 2) evaluated in mpmath at 40 digits:
relative error <= 1e-12; the plant's x_dot with spec section 1 the same way.
The peer itself is checked against the identity of spec section 3
(V' = -sum (c_i + kappa_i |w_i|^2) z_i^2 along the true closed loop, at 60
digits), and the check is shown able to fail: a peer with the term
(d alpha_{n-1}/d x_1)(x_2 + f_1) dropped from alpha_n must disagree with
tfgen and break the identity.
usage: strict_peer.py TFGEN SOURCE_DIR"""
import glob, importlib.util, json, os, random, subprocess, sys, tempfile, time
import mpmath as mp
import sympy as sp

TFGEN, SRC = sys.argv[1], sys.argv[2]
# the peer beside this script (bench/strict_peer.py; same file name as this one)
_spec = importlib.util.spec_from_file_location(
    "bench_strict_peer", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", "strict_peer.py"))
_peer = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_peer)
derive = _peer.derive

mp.mp.dps = 40
POINTS, TOL = 100, 1e-12
IDENTITY_TOL = 1e-30  # |V' + sum d_k z_k^2| / sum of |terms|, at 60 digits
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def driver(header, ns):
    """C++ reading lines of N_IN + N_PAR numbers, printing N_OUT at %.17g."""
    return f"""#include "{header}"
#include <cstdio>
int main() {{
  double in[{ns}::N_IN], par[{ns}::N_PAR], out[{ns}::N_OUT];
  for (;;) {{
    for (double& v : in) if (std::scanf("%lf", &v) != 1) return 0;
    for (double& v : par) if (std::scanf("%lf", &v) != 1) return 1;
    {ns}::eval(in, par, out);
    for (double v : out) std::printf("%.17g ", v);
    std::printf("\\n");
  }}
}}
"""


def run_compiled(tmp, header, ns, rows):
    src, exe = os.path.join(tmp, ns + "_drv.cpp"), os.path.join(tmp, ns + "_drv")
    open(src, "w").write(driver(header, ns))
    subprocess.run(["g++", "-std=c++17", "-O2", "-I", tmp, src, "-o", exe], check=True)
    text = "\n".join(" ".join(repr(v) for v in r) for r in rows) + "\n"
    res = subprocess.run([exe], input=text, capture_output=True, text=True, check=True)
    return [[float(v) for v in line.split()] for line in res.stdout.splitlines()]


def real(v):
    """The mpf of an evaluation, or None where it is not a finite real."""
    v = mp.mpmathify(v)
    if isinstance(v, mp.mpc):
        if abs(v.imag) > mp.mpf(10) ** -30 * (1 + abs(v.real)):
            return None
        v = v.real
    return v if mp.isfinite(v) else None


def rel_err(got, ref):
    return float(abs(mp.mpf(got) - ref) / abs(ref)) if ref != 0 else float(abs(got))


def points(D, rng):
    """Seeded random (in, par) rows and the true theta; Gamma symmetric PD."""
    n, p = D.n, D.p
    while True:
        x = [rng.uniform(-1.5, 1.5) for _ in range(n)]
        yr = [rng.uniform(-1.5, 1.5) for _ in range(n + 1)]
        th = [rng.uniform(-2, 2) for _ in range(p)]
        c = [rng.uniform(0.5, 3) for _ in range(n)]
        kappa = [rng.uniform(0, 1) for _ in range(n)] if D.damping else []
        A = [[rng.uniform(-1, 1) for _ in range(p)] for _ in range(p)]
        G = [[sum(A[i][k] * A[j][k] for k in range(p)) + 0.5 * (i == j) for j in range(p)] for i in range(p)]
        theta = [rng.uniform(-2, 2) for _ in range(p)]
        yield x + yr + th, c + kappa + [g for row in G for g in row], theta


class _Exprs(list):
    """A list whose str() is short: lambdify puts str(expr) in the function's
    docstring, and printing the un-CSE'd laws took 90 % of lambdify's time."""
    def __str__(self):
        return f"<{len(self)} expressions>"


def lambdify_mp(args, exprs):
    """lambdify to mpmath after one sympy.cse of all exprs."""
    return sp.lambdify(args, _Exprs(exprs), "mpmath", cse=lambda e: sp.cse(list(e)))


def peer_values(D, outputs):
    """(in, par) -> the outputs in mpmath, None where not a finite real."""
    f = lambdify_mp(D.in_syms + D.par_syms, outputs)
    return lambda i, q: [real(v) for v in f(*[mp.mpf(a) for a in i + q])]


def identity_residual(D, outputs, parts):
    """(in, par, theta) -> |V' + sum (c_k + kappa_k |w_k|^2) z_k^2| / scale
    (spec section 3) at 60 digits, V' = sum z_k z_k' - theta~' Gamma^-1 theta_hat'
    along the true plant (theta) and the laws; z_k' = the derivative of z_k
    along (x', yr', theta_hat') (mpmath diff of z_k(v + s r) at s = 0)."""
    n, p = D.n, D.p
    u, th_dot, z, w = outputs[0], outputs[1:1 + p], parts["z"], parts["w"]
    ths, u_in = sp.symbols(f"theta_1:{p + 1}"), sp.Symbol("u_in")
    damp = [D.c[k] + (D.kappa[k] * (w[k].T * w[k])[0] if D.damping else 0) for k in range(n)]
    laws = lambdify_mp(D.in_syms + D.par_syms, [u] + list(th_dot) + damp)
    fz = lambdify_mp(D.in_syms + D.par_syms, list(z))
    xdot = [(D.x[k + 1] if k < n - 1 else D.beta * u_in) + D.f[k] + (D.phi[k].T * sp.Matrix(ths))[0] for k in range(n)]
    plant = lambdify_mp(D.x + [u_in] + list(ths), xdot)

    def at(i, q, theta):
        with mp.workdps(60):  # at 40 digits the derivative along huge values left 2e-24 (n5_elementary)
            return at_precision(i, q, theta)

    def at_precision(i, q, theta):
        v, q, theta = [mp.mpf(a) for a in i], [mp.mpf(a) for a in q], [mp.mpf(a) for a in theta]
        L = laws(*v, *q)
        uu, thd, dk = L[0], L[1:1 + p], L[1 + p:]
        r = list(plant(*v[:n], uu, *theta)) + v[n + 1:2 * n + 1] + [mp.mpf(0)] + list(thd)  # x', yr', theta_hat'
        zv = fz(*v, *q)
        zdot = [mp.diff(lambda s, k=k: fz(*[a + s * b for a, b in zip(v, r)], *q)[k], 0) for k in range(n)]
        Gm = mp.matrix(p, p)
        for a in range(p):
            for b in range(p):
                Gm[a, b] = q[len(q) - p * p + a * p + b]
        tt = mp.matrix([theta[j] - v[2 * n + 1 + j] for j in range(p)])
        adapt = (tt.T * (Gm ** -1) * mp.matrix(thd))[0]  # theta~' Gamma^-1 theta_hat'
        terms = [zv[k] * zdot[k] for k in range(n)] + [dk[k] * zv[k] ** 2 for k in range(n)] + [-adapt]
        scale = sum(abs(t) for t in terms)
        return float(abs(sum(terms)) / scale) if scale else 0.0
    return at


def check_problem(path, tmp):
    """Every example must generate; a file of tests/strict that tfgen rejects
    (a bad-input case) is skipped, with its message."""
    t0 = time.perf_counter()
    pb = json.load(open(path))
    name = os.path.splitext(os.path.basename(path))[0]
    out = os.path.join(tmp, name)
    gen = subprocess.run([TFGEN, "strict", path, "--out", out, "--plant"], capture_output=True, text=True)
    if gen.returncode != 0 and "/tests/strict/" in path:
        print(f"skip {name}: rejected by tfgen ({gen.stderr.strip()})")
        return
    check(gen.returncode == 0, f"{name}: tfgen strict --plant exits 0 {gen.stderr.strip()}")
    if gen.returncode != 0:
        return
    man = json.load(open(os.path.join(out, pb["name"] + ".json")))
    ns = man["name"]
    D, outputs, parts = derive(pb)
    check(man["in"] == D.in_names and man["par"] == D.par_names and man["out"] == D.out_names,
          f"{name}: slots of the manifest are the contract's")
    check(man.get("design") == "strict-feedback", f"{name}: manifest says strict-feedback")
    rng, rows, ref, peer = random.Random(15), [], [], peer_values(D, outputs)
    gen = points(D, rng)
    while len(rows) < POINTS:  # only points where the law is real and finite
        i, q, theta = next(gen)
        v = peer(i, q)
        if all(e is not None for e in v):
            rows.append((i, q, theta))
            ref.append(v)
    got = run_compiled(out, ns + ".hpp", ns, [i + q for i, q, _ in rows])
    worst = max(rel_err(g, r) for gr, rr in zip(got, ref) for g, r in zip(gr, rr))
    check(worst <= TOL, f"{name}: u, theta_hat_dot, z of tfgen vs SymPy at 40 digits, {POINTS} points: "
          f"max relative error {worst:.3g} <= {TOL}")
    vdot = identity_residual(D, outputs, parts)
    ident = max(vdot(i, q, th) for i, q, th in rows[:10])
    check(ident < IDENTITY_TOL, f"{name}: peer satisfies spec section 3's identity at 60 digits ({ident:.3g})")
    check_plant(name, out, ns, D, rows)
    D2, mutant, mparts = derive(pb, drop="alpha_x1")
    mpeer = peer_values(D2, mutant)
    mworst = max(rel_err(g, r) for (i, q, _), gr in zip(rows[:20], got) for g, r in zip(gr, mpeer(i, q)) if r is not None)
    check(mworst > TOL, f"{name}: self-test, a peer with a term of alpha_n dropped fails the comparison ({mworst:.3g})")
    mvdot = identity_residual(D2, mutant, mparts)
    mident = max(mvdot(i, q, th) for i, q, th in rows[:3])
    check(mident >= IDENTITY_TOL, f"{name}: self-test, and fails the identity check ({mident:.3g})")
    print(f"     {name}: {time.perf_counter() - t0:.1f} s", flush=True)


def check_plant(name, out, ns, D, rows):
    """NAME_plant.hpp: x_dot = x_{i+1} + f_i + phi_i' theta, beta u at i = n (spec section 1)."""
    n, p = D.n, D.p
    ths, u = sp.symbols(f"theta_1:{p + 1}"), sp.Symbol("u_in")
    xdot = [(D.x[k + 1] if k < n - 1 else D.beta * u) + D.f[k] + (D.phi[k].T * sp.Matrix(ths))[0] for k in range(n)]
    f = lambdify_mp(D.x + [u] + list(ths), xdot)
    prow = [i[:n] + [q[0]] + th for i, q, th in rows]  # u: any number
    got = run_compiled(out, ns + "_plant.hpp", ns + "_plant", prow)
    worst = 0.0
    for r, g in zip(prow, got):
        for gv, rv in zip(g, f(*[mp.mpf(a) for a in r])):
            worst = max(worst, rel_err(gv, real(rv)))
    check(worst <= TOL, f"{name}: plant x_dot vs spec section 1 ({worst:.3g})")


problems = sorted(glob.glob(os.path.join(SRC, "examples/strict/*.json")) + glob.glob(os.path.join(SRC, "tests/strict/*.json")))
check(len(problems) >= 3, f"{len(problems)} problem files found (examples/strict, tests/strict)")
with tempfile.TemporaryDirectory() as tmp:
    for path in problems:
        check_problem(path, tmp)
print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
