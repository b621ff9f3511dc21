#!/usr/bin/python3
"""Problem files of the strict-feedback benchmark (bench/strict.sh, issue 15):
  chain N   the textbook chain x1' = x2 + theta x1^2, x2' = x3, ..., xN' = u
            (KKK95 Section 4.2's example, generalised to order N)
  p3        n = 5, p = 3: x1' = x2 + theta1 x1^2, x2' = x3 + theta2 sin(x1),
            x3' = x4 + theta3 x1 x2, x4' = x5, x5' = u (strict feedback: phi_i
            of x1 .. x_i only)
usage: strict_gen.py chain N | p3     (writes the JSON to stdout)"""
import json, sys


def chain(n):
    return {"name": f"chain_n{n}", "design": "strict-feedback", "states": [f"x{i}" for i in range(1, n + 1)],
            "theta": ["theta1"], "f": ["0"] * n, "phi": [["x1^2"]] + [["0"]] * (n - 1), "beta": "1",
            "damping": False}


def p3():
    n = 5
    phi = [["x1^2", "0", "0"], ["0", "sin(x1)", "0"], ["0", "0", "x1*x2"]] + [["0", "0", "0"]] * 2
    return {"name": "p3_n5", "design": "strict-feedback", "states": [f"x{i}" for i in range(1, n + 1)],
            "theta": ["theta1", "theta2", "theta3"], "f": ["0"] * n, "phi": phi, "beta": "1", "damping": False}


if __name__ == "__main__":
    print(json.dumps(chain(int(sys.argv[2])) if sys.argv[1] == "chain" else p3(), indent=2))
