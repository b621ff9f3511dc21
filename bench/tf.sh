#!/usr/bin/env bash
# Tuning-functions controllers against SymPy's CSE'd C (docs/benchmarks.md
# "Operations and eval against SymPy"), n = rho = 2..5 (and n = rho = 3 with
# a0 = 0 known), in the same run:
#   ops:   the manifest's stats.ops.total; the peer's CSE'd assignments
#          counted by the same rules (strict_peer.py count_ops);
#   peer:  bench/tf_peer.py on the design's DAG before lowering
#          (bench/tf_export), sympy.cse + sympy.ccode, capped at PEER_CAP s;
#   eval:  both codes in one driver (bench/tf_eval.cpp, g++ -O2 for both, the
#          same 256 seeded points): ns per call, minimum of 15 alternating
#          rounds, and valgrind --tool=callgrind instructions per call (the
#          machine is shared: instruction counts do not depend on the load).
# PEER_CACHE=DIR keeps the peer's C and JSON in DIR (tfpeer_N[a].h/.out) and
# uses them when they are there (SymPy's cse takes minutes from n = 4 on).
# Usage: bench/tf.sh [build dir] [n ...]   (prints Markdown rows)
set -euo pipefail
build=${1:-build}; shift || true
sizes=${*:-2 3 4 5}
here=$(cd "$(dirname "$0")" && pwd)
tfgen=$build/codegen/tfgen export=$build/bench/tf_export
py=/usr/bin/python3
cap=${PEER_CAP:-900}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

instr() {  # DRIVER ctl|peer: instructions per call under callgrind
  local out=$1.$2.cg
  valgrind --tool=callgrind --toggle-collect="run_$2" --callgrind-out-file="$out" "$1" "$2" >/dev/null 2>&1
  $py -c "import sys; l=[x for x in open(sys.argv[1]) if x.startswith(('summary:', 'totals:'))]; print(int(l[-1].split()[1]) / 256)" "$out"
}

row() {  # N KNOWN
  local n=$1 known=$2 name=tf_n$1 kargs=()
  [[ -n $known ]] && { name=${name}_${known%%=*}; kargs=(--known "$known"); }
  local dir=$tmp/$name; mkdir -p "$dir"
  "$tfgen" --n "$n" --rho "$n" "${kargs[@]}" --name "$name" --out "$dir" >/dev/null
  local ops; ops=$($py -c "import json, sys; print(json.load(open(sys.argv[1]))['stats']['ops']['total'])" "$dir/$name.json")
  "$export" "$n" "$n" $known >"$dir/export.txt"
  local peer="" cache=${PEER_CACHE:-} key=tfpeer_$n${known:+a}
  if [[ -n $cache && -s $cache/$key.out && -f $cache/$key.h ]]; then
    cp "$cache/$key.h" "$dir/peer.h"; peer=$(cat "$cache/$key.out")
  else
    peer=$(timeout "$cap" $py "$here/tf_peer.py" "$dir/export.txt" --c "$dir/peer.h") || { peer=""; rm -f "$dir/peer.h"; }
    [[ -n $cache && -n $peer ]] && { cp "$dir/peer.h" "$cache/$key.h"; echo "$peer" >"$cache/$key.out"; }
  fi
  if [[ -z $peer ]]; then
    echo "| n = rho = $n ${known:+($known)} | $ops | > $cap s (cse not finished) | - | - | - | - | - | - | - |"; return
  fi
  g++ -O2 -std=c++17 -I "$dir" -DCTL_HEADER="\"$name.hpp\"" -DCTL_NS="$name" -DPEER_HEADER="\"peer.h\"" \
    "$here/tf_eval.cpp" -o "$dir/eval"
  local ev ic ip; ev=$("$dir/eval"); ic=$(instr "$dir/eval" ctl); ip=$(instr "$dir/eval" peer)
  $py - "$n" "$known" "$ops" "$peer" "$ev" "$ic" "$ip" <<'PY'
import json, sys
n, known, ops, peer, ev, ic, ip = sys.argv[1:]
pr, ev, ic, ip = json.loads(peer), json.loads(ev), float(ic), float(ip)
print(f"| n = rho = {n}{' (' + known + ')' if known else ''} | {ops} | {pr['ops']} | {int(ops) / pr['ops']:.2f} "
      f"| {ev['tfgen_ns']:.1f} | {ev['peer_ns']:.1f} | {ev['peer_ns'] / ev['tfgen_ns']:.2f} "
      f"| {ic:.0f} | {ip:.0f} | {ip / ic:.2f} | {ev['max_rel_diff']:.1e} | {pr['cse_s']:.1f} s |")
PY
}

echo "| design | ops tfgen | ops SymPy-CSE | ops tfgen / SymPy | eval tfgen (ns) | eval SymPy (ns) | eval SymPy / tfgen | instr. tfgen | instr. SymPy | instr. SymPy / tfgen | max rel. diff | SymPy cse + ccode |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in $sizes; do
  [[ $n == 3 ]] && row 3 a0=0
  row "$n" ""
done
