#!/usr/bin/env bash
# LMI designs benchmark (docs/benchmarks.md "LMI designs"): wall time of
# `tfgen lmi --objective X` end to end (read, linearise, solve, check, emit)
# beside the same SDP in SymPy + cvxopt (bench/lmi_peer.py: linearise and
# solve, no checks, no emission), best of 3 each, on the pendulum and a
# 10-state chain. Usage: bench/lmi.sh [path/to/tfgen]   (prints Markdown)
set -euo pipefail
tfgen=${1:-build/codegen/tfgen}
here=$(cd "$(dirname "$0")" && pwd); src=$here/..
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# chain10: x_i' = x_(i+1), x_10' = x_1 + x_5 + u (unstable), z = (x, u)
$py - "$tmp/chain10.json" <<'PY'
import json, sys
n = 10
f = [f"x{i + 2}" for i in range(n - 1)] + ["x1 + x5"]
I = [[1 if i == j else 0 for j in range(n)] for i in range(n)]
json.dump({"name": "chain10", "states": [f"x{i + 1}" for i in range(n)], "inputs": ["u"], "f": f,
           "g": [["0"]] * (n - 1) + [["1"]],
           "performance": {"Bw": I, "C": I + [[0] * n], "D": [[0]] * n + [[1]]}}, open(sys.argv[1], "w"))
PY
cp "$src/examples/convex/pendulum.json" "$tmp/pendulum.json"
$py - "$tmp/pendulum.json" "$src/examples/convex/h2_plant.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); p = json.load(open(sys.argv[2]))
d["performance"] = {"Bw": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                    "C": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]],
                    "D": [[0], [0], [0], [0], [1]]}
json.dump(d, open(sys.argv[1], "w"))
PY
now() { date +%s.%N; }
best3() {  # best3 CMD...: the smallest wall time of 3 runs, in s
  local best=999 t0 t1
  for _ in 1 2 3; do
    t0=$(now); "$@" >/dev/null 2>&1 || true; t1=$(now)
    best=$($py -c "print(min($best, $t1 - $t0))")
  done
  echo "$best"
}
echo "| problem | objective | tfgen ‖K‖ | peer ‖K‖ | tfgen (s) | SymPy + cvxopt (s) | ratio |"
echo "|---|---|---|---|---|---|---|"
for p in pendulum chain10; do
  runs="min-gain:1 h2:0 hinf:0"; [ $p = pendulum ] && runs="min-gain:1 min-gain:5 h2:0 hinf:0"
  for r in $runs; do
    obj=${r%%:*} dec=${r##*:}
    args=("$tmp/$p.json" --objective "$obj" --out "$tmp/o_${p}_$obj")
    label=$obj; [ "$obj" = min-gain ] && args+=(--decay "$dec") && label="min-gain, decay $dec"
    "$tfgen" lmi "${args[@]}" >"$tmp/t.txt" 2>&1 || true
    kt=$(sed -n 's/.*||K|| = \([0-9.e+-]*\).*/\1/p' "$tmp/t.txt" | head -1)
    kp=$($py "$here/lmi_peer.py" "$tmp/$p.json" "$obj" "$dec" | awk '{print $3}')
    tt=$(best3 "$tfgen" lmi "${args[@]}")
    tp=$(best3 $py "$here/lmi_peer.py" "$tmp/$p.json" "$obj" "$dec")
    $py -c "print(f'| $p | $label | ${kt:-none} | $kp | {$tt:.3f} | {$tp:.3f} | {$tp / $tt:.1f}x |')"
  done
done
