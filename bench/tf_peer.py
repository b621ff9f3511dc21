#!/usr/bin/python3
"""SymPy-CSE peer of tfgen's tuning-functions controller (bench/tf.sh): the
design's outputs exactly as tfgen's DAG holds them before lowering
(bench/tf_export.cpp: exact rationals, no sharing chosen by tfgen), rebuilt
as SymPy expressions (SymPy flattens and orders them its own way), then
sympy.cse + sympy.ccode into a C function with the header's slots, the way
one emits C from SymPy today.
usage: tf_peer.py EXPORT.txt --c FILE.h [--func NAME]
prints one JSON line {"build_s", "cse_s", "ops"}; "ops" counts the CSE'd
assignments by the rules of tfgen's printer (strict_peer.count_ops)."""
import json, os, sys, time
import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from strict_peer import count_ops  # noqa: E402

FUNCS = {"sin": sp.sin, "cos": sp.cos, "exp": sp.exp, "log": sp.log, "tanh": sp.tanh, "sqrt": sp.sqrt}


def local(name):
    """tfgen's local name of a slot (emit/printer.cpp local_name)."""
    return "gamma_rho" if name == "gamma" else name.replace("[", "_").replace("]", "")


def read(path):
    """(outputs in slot order, [(in|par, slot, symbol)]) from tf_export's text."""
    node, reads, outs = {}, [], []
    for line in open(path):
        w = line.split()
        if w[0] == "out":
            outs.append(node[int(w[1])])
            continue
        i, kind = int(w[0]), w[1]
        if kind == "const":
            node[i] = sp.Rational(w[2])
        elif kind == "var":
            s = sp.Symbol(local(w[4]))
            reads.append((w[2], int(w[3]), s))
            node[i] = s
        elif kind == "add":
            node[i] = sp.Add(sp.Rational(w[2]), *[sp.Rational(a) * node[int(c)] for c, a in zip(w[3::2], w[4::2])])
        elif kind == "mul":
            node[i] = sp.Mul(sp.Rational(w[2]), *[node[int(b)] ** int(e) for b, e in zip(w[3::2], w[4::2])])
        elif w[2] == "pow":
            node[i] = node[int(w[3])] ** sp.Rational(w[4])
        else:
            node[i] = FUNCS[w[2]](node[int(w[3])])
    return outs, reads


def main(argv):
    out = argv[argv.index("--c") + 1]
    func = argv[argv.index("--func") + 1] if "--func" in argv else "peer_eval"
    t0 = time.perf_counter()
    outputs, reads = read(argv[1])
    t1 = time.perf_counter()
    reps, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("t"))
    lines = [f"static inline void {func}(const double* in, const double* par, double* out) {{"]
    lines += [f"  const double {s} = {arr}[{k}];" for arr, k, s in sorted(reads, key=lambda r: (r[0] != "in", r[1]))]
    lines += [f"  const double {s} = {sp.ccode(e)};" for s, e in reps]
    lines += [f"  out[{k}] = {sp.ccode(e)};" for k, e in enumerate(reduced)]
    lines.append("}")
    t2 = time.perf_counter()
    open(out, "w").write("#include <math.h>\n" + "\n".join(lines) + "\n")
    ops = sum(count_ops(e) for _, e in reps) + sum(count_ops(e) for e in reduced)
    print(json.dumps({"build_s": t1 - t0, "cse_s": t2 - t1, "ops": ops}))


if __name__ == "__main__":
    main(sys.argv)
