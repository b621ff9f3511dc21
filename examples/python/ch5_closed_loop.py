#!/usr/bin/env python3
"""Thesis Chapter 5's closed loop in Python: scipy.integrate.solve_ivp around
the generated controller (tfgen.load), against tfsim's trajectory.csv of the
same run, both with tight tolerances (docs/python.md).

The loop is runtime/tfloop's (spec section 5):
  plant     y = b0/(s(s^2 + a2 s + a1)) u in observer form, b0 = 1, a2 = 1, a1 = 5, a0 = 0:
            x' = A x - a y + b u, y = x1, a = (a2, a1, a0), b = (0, 0, b0)
  filters   eta' = A0 eta + e_n y, lambda' = A0 lambda + e_n u, A0 = A - k e_1', K(s) = (s + 4)^3
  laws      theta_hat' = theta_hat_dot, rho_hat' = rho_hat_dot (the controller's outputs)
  reference y_r = d0/D(s) 1, D = (s^2 + 2*0.7*4.9 s + 4.9^2)^2, its phase vector yr[0..3]
  gains     kappa = 0.5: c = d = 0.5, Gamma = 0.5 I, gamma = 0.5 (tfsim --gains kappa=0.5)
  start     everything 0 but rho_hat(0) = 1

    PYTHONPATH=build/python /usr/bin/python3 examples/python/ch5_closed_loop.py --out /tmp/ch5
prints max |y - y_tfsim| over the samples; exit 1 when it exceeds --tol (1e-8).
"""
import argparse
import csv
import os
import subprocess
import sys

import numpy as np
from scipy.integrate import solve_ivp

import tfgen

N = 3                                  # plant order; rho = 3, q = 3 unknown parameters (a2, a1, b0)
K_FILTER = np.array([12.0, 48.0, 64.0])  # K(s) = (s + 4)^3
A_PLANT = np.array([1.0, 5.0, 0.0])   # a2, a1, a0
B0 = 1.0
KAPPA = 0.5


def parameters(c):
    """par by slot name: filter gains, c_i = d_i = kappa, Gamma = kappa I, gamma = kappa, sgn(b0)."""
    par = np.zeros(len(c.par_names))
    for i in range(N):
        par[c.slot("par", "k[%d]" % (i + 1))] = K_FILTER[i]
        par[c.slot("par", "c[%d]" % (i + 1))] = KAPPA
        par[c.slot("par", "d[%d]" % (i + 1))] = KAPPA
        par[c.slot("par", "Gamma[%d][%d]" % (i + 1, i + 1))] = KAPPA
    par[c.slot("par", "gamma")] = KAPPA
    par[c.slot("par", "sgn_b")] = np.sign(B0)
    return par


def closed_loop(c, par):
    """The right-hand side over the state (x[3], eta[3], lambda[3], theta_hat[3], rho_hat, yr[4])."""
    ix, ie, il, it, ir, iy = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), 12, slice(13, 17)
    names = lambda base, k: [c.slot("in", "%s[%d]" % (base, i)) for i in k]
    in_y, in_rho = c.slot("in", "y"), c.slot("in", "rho_hat")
    in_yr, in_eta = names("yr", range(4)), names("eta", range(1, 4))
    in_lambda, in_theta = names("lambda", range(1, 4)), names("theta_hat", range(1, 4))
    out_u = c.slot("out", "u")
    out_theta = [c.slot("out", "theta_hat_dot[%d]" % i) for i in range(1, 4)]
    out_rho = c.slot("out", "rho_hat_dot")
    A0 = np.zeros((N, N))
    A0[:, 0] = -K_FILTER
    A0[:N - 1, 1:] = np.eye(N - 1)
    D = np.polymul([1, 2 * 0.7 * 4.9, 4.9 ** 2], [1, 2 * 0.7 * 4.9, 4.9 ** 2])  # highest power first
    inp = np.zeros(len(c.in_names))

    def rhs(t, s):
        y = s[0]
        inp[in_y], inp[in_rho] = y, s[ir]
        inp[in_yr], inp[in_eta], inp[in_lambda], inp[in_theta] = s[iy], s[ie], s[il], s[it]
        out = c.eval(inp, par)
        u = out[out_u]
        d = np.empty(17)
        d[ix] = np.array([s[1], s[2], 0.0]) - A_PLANT * y + np.array([0.0, 0.0, B0 * u])
        d[ie] = A0 @ s[ie] + np.array([0.0, 0.0, y])
        d[il] = A0 @ s[il] + np.array([0.0, 0.0, u])
        d[it] = out[out_theta]
        d[ir] = out[out_rho]
        yr = s[iy]
        d[iy] = np.concatenate([yr[1:], [D[4] * 1.0 - D[4:0:-1] @ yr]])
        return d

    return rhs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="work directory (the controller, tfsim's run)")
    ap.add_argument("--t-end", type=float, default=4.0)
    ap.add_argument("--tol", type=float, default=1e-8, help="largest |y - y_tfsim| accepted")
    ap.add_argument("--tfsim", default=os.environ.get("TFSIM_EXE") or tfgen.executable("tfsim"))
    a = ap.parse_args()

    g = tfgen.generate("tf", n=3, rho=3, known={"a0": 0}, out=os.path.join(a.out, "ctl"))
    run = os.path.join(a.out, "tfsim")
    subprocess.run([a.tfsim, "--header", g["header"], "--plant", "b0=1,a2=1,a1=5", "--gains", "kappa=0.5",
                    "--t-end", repr(a.t_end), "--integrator", "adaptive", "--rtol", "1e-12", "--atol", "1e-14",
                    "--no-plots", "--quiet", "--out", run], check=True)
    with open(os.path.join(run, "trajectory.csv")) as f:
        rows = list(csv.reader(f))
    col = {name: k for k, name in enumerate(rows[0])}
    data = np.array(rows[1:], dtype=float)
    t, y_tfsim = data[:, col["t"]], data[:, col["y"]]

    c = tfgen.load(g["header"])
    s0 = np.zeros(17)
    s0[12] = 1.0  # rho_hat(0)
    sol = solve_ivp(closed_loop(c, parameters(c)), (t[0], t[-1]), s0, method="DOP853", t_eval=t,
                    rtol=1e-12, atol=1e-14)
    if not sol.success:
        sys.exit("ch5_closed_loop: solve_ivp failed: %s" % sol.message)
    err = np.abs(sol.y[0] - y_tfsim)
    k = int(np.argmax(err))
    print("ch5_closed_loop: %d samples over [0, %g] s: max |y - y_tfsim| = %.3g at t = %g (y = %.6f)"
          % (len(t), t[-1], err[k], t[k], y_tfsim[k]))
    sys.exit(0 if err[k] <= a.tol else 1)


if __name__ == "__main__":
    main()
