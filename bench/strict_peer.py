#!/usr/bin/python3
"""Peer of `tfgen strict` (issue 15): the tuning-functions design for a plant
in parametric strict-feedback form (spec strict-feedback.md section 2, Table
4.1 of KKK95 with known drift f_i, beta(x) and the optional damping) derived
in SymPy the way a control engineer does it today: symbols, diff, the
recursion for alpha_i, tau_i, w_i, z_i as explicit expressions, then
sympy.cse + sympy.ccode into a C function with tfgen's slot contract:
  in:  x[1..n], yr[0..n], theta_hat[1..p]
  par: c[1..n], kappa[1..n] (damping only), Gamma[1][1..p] .. Gamma[p][p]
  out: u, theta_hat_dot[1..p], z[1..n]
usage: strict_peer.py PROBLEM.json [--c FILE.h] [--func NAME]
prints one JSON line {"n", "p", "derive_s", "print_s", "ops", "import_s"}:
derive = parse + recursion, print = cse + ccode (import of SymPy apart); "ops" counts the CSE'd assignments the way
tfgen's printer counts its emitted code (codegen/emit/printer.cpp, see
count_ops below).  Importable: derive(problem) for tests/strict_peer.py."""
import json, sys, time
T_IMPORT = time.perf_counter()
import sympy as sp
from sympy.parsing.sympy_parser import parse_expr, standard_transformations, rationalize
T_IMPORT = time.perf_counter() - T_IMPORT

FUNCS = {f.__name__: f for f in (sp.sin, sp.cos, sp.tan, sp.exp, sp.log, sp.tanh, sp.sinh, sp.cosh,
                                 sp.sqrt, sp.atan, sp.asin, sp.acos, sp.Abs)}
FUNCS.update(pow=sp.Pow, abs=sp.Abs, Pi=sp.pi)


def parse(text, names):
    """A GiNaC-syntax expression (x^2, sin(x1)) over the state names, exact."""
    glob = {"Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational, "Symbol": sp.Symbol, **FUNCS}
    e = parse_expr(str(text).replace("^", "**"), local_dict=dict(names), global_dict=glob,
                   transformations=standard_transformations + (rationalize,))
    unknown = e.free_symbols - set(names.values())
    if unknown:
        raise ValueError(f"unknown name {sorted(map(str, unknown))[0]} in '{text}'")
    return sp.sympify(e)


class Design:
    """The slots (spec section 5) and the expressions of the design."""

    def __init__(self, pb):
        self.n, self.p = len(pb["states"]), len(pb["theta"])
        n, p = self.n, self.p
        self.damping = bool(pb.get("damping", False))
        self.x = [sp.Symbol(f"x_{i}") for i in range(1, n + 1)]
        self.yr = [sp.Symbol(f"yr_{k}") for k in range(n + 1)]
        self.th = [sp.Symbol(f"th_{j}") for j in range(1, p + 1)]
        self.c = [sp.Symbol(f"c_{i}") for i in range(1, n + 1)]
        self.kappa = [sp.Symbol(f"kappa_{i}") for i in range(1, n + 1)] if self.damping else []
        self.G = sp.Matrix(p, p, lambda i, j: sp.Symbol(f"Gamma_{i + 1}_{j + 1}"))
        names = dict(zip(pb["states"], self.x))
        self.f = [parse(s, names) for s in pb.get("f", ["0"] * n)]
        self.phi = [sp.Matrix([parse(s, names) for s in row]) for row in pb["phi"]]
        self.beta = parse(pb.get("beta", "1"), names)
        self.in_syms = self.x + self.yr + self.th
        self.par_syms = self.c + self.kappa + list(self.G)  # Matrix iterates row-major
        self.in_names = ([f"x[{i}]" for i in range(1, n + 1)] + [f"yr[{k}]" for k in range(n + 1)]
                         + [f"theta_hat[{j}]" for j in range(1, p + 1)])
        self.par_names = ([f"c[{i}]" for i in range(1, n + 1)]
                          + ([f"kappa[{i}]" for i in range(1, n + 1)] if self.damping else [])
                          + [f"Gamma[{i}][{j}]" for i in range(1, p + 1) for j in range(1, p + 1)])
        self.out_names = ["u"] + [f"theta_hat_dot[{j}]" for j in range(1, p + 1)] + [f"z[{i}]" for i in range(1, n + 1)]


def derive(pb, drop=None):
    """Table 4.1 with known drift (spec section 2). Returns (design, outputs in
    slot order, {"z", "w", "tau", "alpha"}). drop="alpha_x1" leaves out the
    term (d alpha_{n-1}/d x_1)(x_2 + f_1) of alpha_n (a mutant for the test's
    self-check; for n = 1, the term -c_1 z_1)."""
    D = Design(pb)
    n, x, yr, th, G = D.n, D.x, D.yr, sp.Matrix(D.th), D.G
    d_th = lambda a: sp.Matrix([[sp.diff(a, t) for t in D.th]])  # row d alpha / d theta_hat
    z, w, tau, alpha = [], [], [sp.zeros(D.p, 1)], [sp.Integer(0)]
    for i in range(1, n + 1):
        a_prev = alpha[i - 1]
        z_i = x[i - 1] - yr[i - 1] - a_prev
        z.append(z_i)
        dx = [sp.diff(a_prev, x[k - 1]) for k in range(1, i)]  # d alpha_{i-1} / d x_k
        w_i = D.phi[i - 1] - sum((dx[k - 1] * D.phi[k - 1] for k in range(1, i)), sp.zeros(D.p, 1))
        w.append(w_i)
        tau_i = tau[i - 1] + w_i * z_i
        tau.append(tau_i)
        c_i = D.c[i - 1] + (D.kappa[i - 1] * (w_i.T * w_i)[0] if D.damping else 0)
        z_prev = z[i - 2] if i > 1 else 0
        a_i = -z_prev - (0 if (drop == "alpha_x1" and n == 1) else c_i * z_i) - D.f[i - 1] - (w_i.T * th)[0]
        for k in range(1, i):
            if not (drop == "alpha_x1" and i == n and k == 1):
                a_i += dx[k - 1] * (x[k] + D.f[k - 1])
            a_i += sp.diff(a_prev, yr[k - 1]) * yr[k]
        a_i += (d_th(a_prev) * G * tau_i)[0]
        for k in range(2, i):
            a_i += (d_th(alpha[k - 1]) * G * w_i)[0] * z[k - 1]
        alpha.append(a_i)
    u = (alpha[n] + yr[n]) / D.beta
    th_dot = G * tau[n]
    return D, [u] + list(th_dot) + z, {"z": z, "w": w, "tau": tau, "alpha": alpha}


def count_ops(e):
    """Operations as tfgen's printer counts them (codegen/emit/printer.cpp):
    k-1 additions per sum of k terms, a numeric coefficient other than +-1 one
    multiplication, x^k (|k| <= 8) k-1 multiplications in the numerator or the
    denominator, one division per denominator, pow(x, k) beyond that and every
    function call 1; negation is free."""
    if e.is_Atom:
        return 0
    if e.is_Add:
        return len(e.args) - 1 + sum(count_ops(a) for a in e.args)
    if e.is_Mul or e.is_Pow:
        coef, factors = e.as_coeff_mul() if e.is_Mul else (sp.Integer(1), (e,))
        num = den = ops = 0
        for f in factors:
            b, k = f.as_base_exp() if f.is_Pow else (f, sp.Integer(1))
            if k.is_Integer and abs(k) <= 8:
                num, den = (num + int(k), den) if k > 0 else (num, den - int(k))
                ops += count_ops(b)
            elif k.is_Integer:
                num, den = (num + 1, den) if k > 0 else (num, den + 1)
                ops += 1 + count_ops(b)
            else:  # sqrt, pow(x, r): a call
                num += 1
                ops += 1 + count_ops(b) + count_ops(k)
        if abs(coef) != 1 or num == 0:
            num += 1
        return ops + num - 1 + (den - 1 + 1 if den > 0 else 0)
    return 1 + sum(count_ops(a) for a in e.args)  # a function call


def c_function(D, outputs, func):
    """sympy.cse + sympy.ccode into `static inline void func(in, par, out)`;
    returns (C text, ops of the CSE'd assignments)."""
    reps, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("t"))
    lines = [f"static inline void {func}(const double* in, const double* par, double* out) {{"]
    lines += [f"  const double {s} = in[{k}];" for k, s in enumerate(D.in_syms)]
    lines += [f"  const double {s} = par[{k}];" for k, s in enumerate(D.par_syms)]
    lines += [f"  const double {s} = {sp.ccode(e)};" for s, e in reps]
    lines += [f"  out[{k}] = {sp.ccode(e)};" for k, e in enumerate(reduced)]
    lines.append("}")
    ops = sum(count_ops(e) for _, e in reps) + sum(count_ops(e) for e in reduced)
    return "#include <math.h>\n" + "\n".join(lines) + "\n", ops


def main(argv):
    pb = json.load(open(argv[1]))
    out = argv[argv.index("--c") + 1] if "--c" in argv else None
    func = argv[argv.index("--func") + 1] if "--func" in argv else "peer_eval"
    t0 = time.perf_counter()
    D, outputs, _ = derive(pb)
    t1 = time.perf_counter()
    text, ops = c_function(D, outputs, func)
    t2 = time.perf_counter()
    if out:
        open(out, "w").write(text)
    print(json.dumps({"n": D.n, "p": D.p, "derive_s": t1 - t0, "print_s": t2 - t1, "ops": ops, "import_s": T_IMPORT}))


if __name__ == "__main__":
    main(sys.argv)
