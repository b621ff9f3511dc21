#!/usr/bin/env python3
"""Example 6.4's basin as a vectorised NumPy Monte Carlo over the generated
controller (tfgen.load), against tfsim state --basin (docs/python.md).

The plant x' = f(x) + g(x) u is read from the problem file
(examples/convex/ex6_4.json) with SymPy and evaluated by NumPy; u = c(x) is
the controller tfgen sos synthesised, evaluated for every live sample in one
call. The initial states are tfsim's own draws (runtime/state/basin.cpp:
splitmix64 of the seed and the sample index), so both sweeps integrate the
same samples: here all at once by classical RK4 with step --dt, there one by
one by Dormand-Prince (rtol 1e-9). Outcomes as tfsim's: converged at the
first multiple of --sample with |x| < 1e-3, diverged when |x| > 1e6 or not
finite, else slow at t_end.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/basin_ex6_4.py --out /tmp/basin
prints both sweeps' counts, the samples whose outcomes differ and those that
converge at another sample time; exit 1 when more than --max-differ (0.5 %)
of the samples differ in either.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

import numpy as np
import sympy

import tfgen

MASK = np.uint64(0xFFFFFFFFFFFFFFFF)


def splitmix64(z):
    """runtime/state/basin.cpp's splitmix64 on uint64 arrays (arithmetic mod 2^64)."""
    with np.errstate(over="ignore"):
        z = z + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def draw(lo, hi, seed, count):
    """Samples 0 .. count-1 of the box [lo, hi], as state::draw (seed, k) draws them."""
    k = np.arange(count, dtype=np.uint64)[:, None]
    d = np.arange(len(lo), dtype=np.uint64)[None, :]
    with np.errstate(over="ignore"):
        h = splitmix64(splitmix64(np.array([seed], dtype=np.uint64)) ^ splitmix64(k * np.uint64(64) + d))
    u = (h >> np.uint64(11)).astype(np.float64) * 2.0 ** -53
    return np.asarray(lo) + u * (np.asarray(hi) - np.asarray(lo))


def plant(problem):
    """f(X) + g(X) U for X (N, n), U (N, m), from the file's expressions (h = 1 here)."""
    xs = sympy.symbols(problem["states"])
    parse = lambda e: sympy.sympify(e, locals={s.name: s for s in xs})
    f = [sympy.lambdify(xs, parse(e), "numpy") for e in problem["f"]]
    g = [[sympy.lambdify(xs, parse(e), "numpy") for e in row] for row in problem["g"]]
    if "h" in problem:
        sys.exit("basin_ex6_4: a problem file with h is not handled by this example")

    def rhs(X, U):
        cols = [X[:, i] for i in range(X.shape[1])]
        d = np.empty_like(X)
        for i in range(X.shape[1]):
            d[:, i] = f[i](*cols) + sum(g[i][j](*cols) * U[:, j] for j in range(U.shape[1]))
        return d

    return rhs


def monte_carlo(ctl, rhs, x0, t_end, dt, sample, tol=1e-3, bound=1e6):
    """Outcomes (0 converged, 1 diverged, 2 slow) and times to converge of every sample, integrated together."""
    n = len(x0)
    outcome = np.full(n, 2)
    t_conv = np.full(n, -1.0)
    live = np.arange(n)
    X = x0.copy()
    per_sample = int(round(sample / dt))
    u_slot = ctl.slot("out", "u")
    # The controller's inputs are the plant's states, in the same order.
    F = lambda Y: rhs(Y, ctl.eval(Y)[:, [u_slot]])
    steps = int(round(t_end / dt))
    norm0 = np.linalg.norm(X, axis=1)
    done = norm0 < tol
    outcome[done], t_conv[done] = 0, 0.0
    X, live = X[~done], live[~done]
    for s in range(1, steps + 1):
        with np.errstate(over="ignore", invalid="ignore"):
            k1 = F(X)
            k2 = F(X + 0.5 * dt * k1)
            k3 = F(X + 0.5 * dt * k2)
            k4 = F(X + dt * k3)
            X = X + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            nx = np.linalg.norm(X, axis=1)
        div = ~np.isfinite(nx) | (nx > bound)
        conv = (nx < tol) & ~div & (s % per_sample == 0)
        outcome[live[div]] = 1
        outcome[live[conv]], t_conv[live[conv]] = 0, s * dt
        keep = ~(div | conv)
        X, live = X[keep], live[keep]
        if len(live) == 0:
            break
    return outcome, t_conv


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="work directory (the controller, tfsim's run)")
    ap.add_argument("--problem", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "convex", "ex6_4.json"))
    ap.add_argument("--controller", help="an ex6_4.hpp already generated (default: tfgen sos into OUT/ctl)")
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--t-end", type=float, default=40.0)
    ap.add_argument("--dt", type=float, default=0.01, help="the RK4 step (--sample must be a multiple)")
    ap.add_argument("--sample", type=float, default=0.01)
    ap.add_argument("--max-differ", type=float, default=0.005,
                    help="largest share of samples whose outcomes or times to converge differ")
    ap.add_argument("--tfsim", default=os.environ.get("TFSIM_EXE") or tfgen.executable("tfsim"))
    a = ap.parse_args()
    lo, hi = [-3.0, -3.0], [3.0, 3.0]
    box = "x1=-3:3,x2=-3:3"

    header = a.controller or tfgen.generate("sos", a.problem, out=os.path.join(a.out, "ctl"))["header"]
    run = os.path.join(a.out, "tfsim")
    t0 = time.perf_counter()
    subprocess.run([a.tfsim, "state", a.problem, "--controller", header, "--basin", box, "--samples", str(a.samples),
                    "--seed", str(a.seed), "--t-end", repr(a.t_end), "--sample", repr(a.sample),
                    "--no-plots", "--quiet", "--out", run], check=True)
    t_tfsim = time.perf_counter() - t0
    with open(os.path.join(run, "summary.json")) as f:
        ref = json.load(f)["basins"][0]
    with open(os.path.join(run, "basin_01.csv")) as f:
        rows = list(csv.reader(f))[1:]
    ref_outcome = np.array([int(r[1]) for r in rows])
    ref_x0 = np.array([[float(v) for v in r[2:4]] for r in rows])
    ref_t = np.array([float(r[4]) for r in rows])

    x0 = draw(lo, hi, a.seed, a.samples)
    if not np.array_equal(x0, ref_x0):
        sys.exit("basin_ex6_4: the draws differ from tfsim's basin_01.csv (runtime/state/basin.cpp changed?)")
    with open(a.problem) as f:
        problem = json.load(f)
    ctl = tfgen.load(header)
    if list(ctl.in_names) != problem["states"] or ctl.n_par:
        sys.exit("basin_ex6_4: the controller's inputs %s are not the states %s" % (ctl.in_names, problem["states"]))
    t0 = time.perf_counter()
    outcome, t_conv = monte_carlo(ctl, plant(problem), x0, a.t_end, a.dt, a.sample)
    t_numpy = time.perf_counter() - t0

    counts = [int(np.sum(outcome == k)) for k in range(3)]
    differ = np.flatnonzero(outcome != ref_outcome)
    both = (outcome == 0) & (ref_outcome == 0)
    dt_conv = np.abs(t_conv[both] - ref_t[both])
    late = int(np.sum(dt_conv > 0.5 * a.sample))  # converged at another sample time
    conv = t_conv[outcome == 0]
    print("tfsim state --basin: %d samples: converged %d, diverged %d, slow %d; t_converge median %.4g s (%.2f s wall)"
          % (a.samples, ref["converged"], ref["diverged"], ref["slow"], ref["t_converge_median"], t_tfsim))
    print("NumPy RK4 (dt %g):   %d samples: converged %d, diverged %d, slow %d; t_converge median %.4g s (%.2f s wall)"
          % (a.dt, a.samples, counts[0], counts[1], counts[2], np.median(conv) if len(conv) else float("nan"), t_numpy))
    print("outcomes differ: %d of %d samples%s" % (len(differ), a.samples,
          "" if not len(differ) else " (e.g. sample %d at x0 = %s)" % (differ[0], x0[differ[0]].tolist())))
    print("time to converge: the same sample time for %d of %d samples converged in both, max difference %.3g s"
          % (int(np.sum(both)) - late, int(np.sum(both)), dt_conv.max() if len(dt_conv) else 0.0))
    sys.exit(0 if len(differ) + late <= a.max_differ * a.samples else 1)


if __name__ == "__main__":
    main()
