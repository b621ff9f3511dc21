#!/usr/bin/python3
"""Vectorised eval of the n = rho = 3 (a0 = 0) controller at N points from
Python (tfgen.load) against a SymPy-lambdify NumPy version of the same
controller and against the same loop in C++ (bench/python_loop), same run,
same points (bench/python.sh, docs/benchmarks.md "Python").
  python_eval.py HEADER EXPORT.txt PYTHON_LOOP WORK [N]
EXPORT.txt: bench/tf_export 3 3 a0=0 (the design's DAG before lowering),
rebuilt in SymPy by bench/tf_peer.py's reader and lambdified to NumPy twice:
as SymPy does by default (cse=False) and with cse=True. Python: eval into a
new array and with out= (no allocation). Python and the C++ program alternate,
3 x 5 rounds each. PEER_DEFAULT=0 leaves out the default lambdify (minutes
per round). Prints one JSON line of seconds (the fastest round; of 2 for
the peers) and ratios."""
import json
import os
import subprocess
import sys
import time

import numpy as np
import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tf_peer import read  # noqa: E402

import tfgen  # noqa: E402


def best(f, rounds):
    t = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        r = f()
        t.append(time.perf_counter() - t0)
    return min(t), r


def main(header, export, loop, work, n=10 ** 6):
    c = tfgen.load(header)
    rng = np.random.default_rng(1)
    x = rng.uniform(-1.0, 1.0, (n, c.n_in))
    x[:, c.slot("in", "rho_hat")] = rng.uniform(0.5, 1.5, n)  # away from 1/rho_hat's pole
    par = rng.uniform(0.5, 1.5, c.n_par)

    outputs, reads = read(export)
    by_slot = {(k, i): s for k, i, s in reads}
    in_syms = [by_slot.get(("in", i), sp.Dummy()) for i in range(c.n_in)]
    par_syms = [by_slot.get(("par", j), sp.Dummy()) for j in range(c.n_par)]
    xt = [x[:, i] for i in range(c.n_in)]

    pts = os.path.join(work, "points.bin")
    with open(pts, "wb") as f:
        np.array([n, c.n_in, c.n_par], dtype=np.float64).tofile(f)
        x.tofile(f)
        par.tofile(f)
    # Python and the C++ program alternate (3 x 5 rounds each), so that both see the same load.
    out, buf = c.eval(x, par), np.empty((n, c.n_out))
    py, py_out, cxx = [], [], []
    for _ in range(3):
        cxx.append(json.loads(subprocess.run([loop, header, pts, "5"], check=True, capture_output=True, text=True).stdout))
        py.append(best(lambda: c.eval(x, par), 5)[0])
        py_out.append(best(lambda: c.eval(x, par, out=buf), 5)[0])
    if abs(cxx[0]["checksum"] - float(np.sum(out))) > 1e-9 * abs(cxx[0]["checksum"]):
        sys.exit("python_eval: the C++ loop's checksum differs from Python's")
    py_s, py_out_s, cxx_s = min(py), min(py_out), min(v["s"] for v in cxx)
    r = {"n": n, "python_s": py_s, "python_out_s": py_out_s, "cxx_loop_s": cxx_s}
    peers = (("lambdify", False), ("lambdify_cse", True))  # SymPy's default, and with cse=True
    if os.environ.get("PEER_DEFAULT") == "0":  # the default lambdify takes minutes per round
        peers = peers[1:]
    for key, cse in peers:
        t0 = time.perf_counter()
        peer = sp.lambdify([in_syms, par_syms], outputs, "numpy", cse=cse)
        r[key + "_build_s"] = time.perf_counter() - t0
        r[key + "_s"], ref = best(lambda: peer(xt, list(par)), 2)
        ref = np.array([np.broadcast_to(v, (n,)) for v in ref]).T
        r[key + "_max_rel_diff"] = float(np.max(np.abs(out - ref) / (1 + np.abs(ref))))
        del peer, ref
    for key, _ in peers:
        r[key + "_over_python"] = r[key + "_s"] / py_s
    r["python_over_cxx"] = py_s / cxx_s
    r["python_out_over_cxx"] = py_out_s / cxx_s
    print(json.dumps(r))
    worst = max(r[key + "_max_rel_diff"] for key, _ in peers)
    if worst > 1e-8:
        sys.exit("python_eval: a lambdified peer differs from eval by %.3g" % worst)


if __name__ == "__main__":
    main(*sys.argv[1:5], *(int(v) for v in sys.argv[5:6]))
