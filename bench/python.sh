#!/usr/bin/env bash
# The Python package's eval (docs/benchmarks.md "Python"): the n = rho = 3
# (a0 = 0) controller at 10^6 points from Python (tfgen.load, the loop in
# C++) against a SymPy-lambdify NumPy version of the same controller and
# against the same loop in a C++ program (bench/python_loop), same run.
# PEER_DEFAULT=0 leaves out the default (cse=False) lambdify: minutes per round.
# Usage: bench/python.sh [build dir] [points]   (prints one JSON line)
set -euo pipefail
build=$(cd "${1:-build}" && pwd); n=${2:-1000000}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$build/codegen/tfgen" --n 3 --rho 3 --known a0=0 --out "$tmp" >/dev/null
"$build/bench/tf_export" 3 3 a0=0 >"$tmp/export.txt"
PYTHONPATH=$build/python /usr/bin/python3 "$here/python_eval.py" "$tmp/tf_n3_m0.hpp" "$tmp/export.txt" \
  "$build/bench/python_loop" "$tmp" "$n"
