#!/usr/bin/env bash
# Strict feedback (issue 15, docs/benchmarks.md "Strict feedback"): `tfgen
# strict` against the SymPy peer bench/strict_peer.py (the same design, SymPy
# diff + cse + ccode) on the textbook chain x1' = x2 + theta x1^2, x2' = x3,
# ..., xn' = u for n = 2..8 and a p = 3 problem at n = 5 (bench/strict_gen.py),
# in the same run:
#   generation: tfgen's whole process, best of 3; the peer's derive + print,
#               one run, capped at PEER_CAP seconds (default 600); once the
#               chain hits the cap, longer chains are not run (the peer's time
#               grows with n) and show "> cap";
#   ops:        the manifest's stats.ops.total; the peer's CSE'd assignments
#               counted by the same rules (strict_peer.py count_ops);
#   eval:       ns per call of both codes in one driver (bench/strict_eval.cpp,
#               g++ -O2 for both, same seeded points, minimum of 15 rounds),
#               and valgrind --tool=callgrind instructions per call of each
#               (independent of the load of a shared machine).
# PEER_CACHE=DIR keeps the peer's C and JSON of each problem in DIR and uses
# them when they are there (the peer takes minutes from n = 6 on).
# Usage: bench/strict.sh [build dir]   (prints Markdown)
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
tfgen=$build/codegen/tfgen
py=/usr/bin/python3
cap=${PEER_CAP:-600}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }
best3() {  # CMD...: the shortest wall time of 3 runs, in s
  local best=1e9 t0 t1
  for rep in 1 2 3; do
    t0=$(now); "$@" >/dev/null; t1=$(now)
    best=$($py -c "print(min($best, $t1 - $t0))")
  done
  echo "$best"
}
instr() {  # DRIVER ctl|peer: instructions per call under callgrind
  local out=$1.$2.cg
  valgrind --tool=callgrind --toggle-collect="run_$2" --callgrind-out-file="$out" "$1" "$2" >/dev/null 2>&1
  $py -c "import sys; l=[x for x in open(sys.argv[1]) if x.startswith(('summary:', 'totals:'))]; print(int(l[-1].split()[1]) / 256)" "$out"
}
field() { $py -c "import json, sys; print(json.loads(sys.argv[1])$2)" "$1"; }

capped=""
row() {  # NAME FAMILY GEN_ARGS...
  local name=$1 family=$2; shift 2
  local dir=$tmp/$name file=$tmp/$name.json
  $py "$here/strict_gen.py" "$@" >"$file"
  local gen; gen=$(best3 "$tfgen" strict "$file" --out "$dir")
  local man=$dir/$name.json
  local ops; ops=$($py -c "import json, sys; print(json.load(open(sys.argv[1]))['stats']['ops']['total'])" "$man")
  local n p; n=$($py -c "import json, sys; print(json.load(open(sys.argv[1]))['n'])" "$man")
  p=$($py -c "import json, sys; print(json.load(open(sys.argv[1]))['p'])" "$man")
  local peer="" peer_h=$dir/peer.h
  local cache=${PEER_CACHE:-}
  if [[ -n $cache && -f $cache/peer_$name.h && -f $cache/peer_$name.out ]]; then
    cp "$cache/peer_$name.h" "$peer_h"; peer=$(cat "$cache/peer_$name.out")
  elif [[ -z $capped || $family != chain ]]; then
    if peer=$(timeout "$cap" $py "$here/strict_peer.py" "$file" --c "$peer_h"); then
      [[ -n $cache ]] && { cp "$peer_h" "$cache/peer_$name.h"; echo "$peer" >"$cache/peer_$name.out"; }
    else
      peer=""; rm -f "$peer_h"; [[ $family == chain ]] && capped=$n
    fi
  fi
  if [[ ! -f $peer_h ]]; then  # no peer code: time tfgen's eval alone
    printf '#define peer_eval(i, q, o) %s::eval(i, q, o)\n' "$name" >"$peer_h"
  fi
  g++ -O2 -std=c++17 -I "$dir" -DCTL_HEADER="\"$name.hpp\"" -DCTL_NS="$name" -DPEER_HEADER="\"peer.h\"" \
    "$here/strict_eval.cpp" -o "$dir/eval"
  local ev; ev=$("$dir/eval")
  local ic ip; ic=$(instr "$dir/eval" ctl); ip=$(instr "$dir/eval" peer)
  $py - "$name" "$n" "$p" "$gen" "$ops" "$ev" "$peer" "$cap" "$capped" "$ic" "$ip" <<'EOF'
import json, sys
name, n, p, gen, ops, ev, peer, cap, capped, ic, ip = sys.argv[1:]
gen, ev, ic, ip = float(gen), json.loads(ev), float(ic), float(ip)
ratio = lambda r: f"{r:.1f}x" if r < 10 else f"{r:.0f}x"
cell = lambda s: f"{s:.3f} s" if s < 10 else f"{s:.1f} s"
if peer:
    pr = json.loads(peer)
    ptime = pr["derive_s"] + pr["print_s"]
    print(f"| {name} | {n} | {p} | {cell(gen)} | {cell(ptime)} ({cell(pr['derive_s'])} + {cell(pr['print_s'])}) "
          f"| {ratio(ptime / gen)} | {ops} | {pr['ops']} | {ev['tfgen_ns']:.1f} | {ev['peer_ns']:.1f} "
          f"| {ev['peer_ns'] / ev['tfgen_ns']:.2f} | {ic:.0f} | {ip:.0f} | {ip / ic:.2f} | {ev['max_rel_diff']:.1e} |")
else:
    why = f"> {cap} s" + ("" if capped == n else f" (n = {capped} hit the cap; not run)")
    print(f"| {name} | {n} | {p} | {cell(gen)} | {why} | > {ratio(float(cap) / gen)} | {ops} | - "
          f"| {ev['tfgen_ns']:.1f} | - | - | {ic:.0f} | - | - | - |")
EOF
}

echo "| problem | n | p | tfgen generation (best of 3) | peer derive + print (one run) | generation ratio | ops tfgen | ops peer | eval tfgen (ns) | eval peer (ns) | eval peer / tfgen | instr. tfgen | instr. peer | instr. peer / tfgen | max rel. diff |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in ${STRICT_SIZES:-2 3 4 5 6 7 8}; do row "chain_n$n" chain chain "$n"; done
row p3_n5 p3 p3
