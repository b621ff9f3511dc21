#!/usr/bin/env bash
# Region-of-attraction benchmark (docs/benchmarks.md "Regions of attraction"):
# wall time and gamma of `tfgen roa` (when this build has it) beside the
# SymPy + cvxopt peer (bench/roa_peer.py: the same programs, no certificate),
# side by side in the same run: (R1) with V fixed, and the V-s iteration for
# degrees 4 and 6, on the examples and on the ring family of
# bench/roa_family.py for n = 2..6. One run each; a run longer than
# ROA_BENCH_TIMEOUT seconds (default 300) is stopped and shown as "> T s".
# ROA_BENCH_RING: the ring sizes (default "2 3 4 5 6"; " " for none);
# ROA_BENCH_EXAMPLES=0 leaves out the examples' table. A third table runs the
# V-s iteration with the peer in tfgen's formulation (--form r1, below).
# Usage: bench/roa.sh [path/to/tfgen]   (prints Markdown)
set -uo pipefail
tfgen=${1:-build/codegen/tfgen}
here=$(cd "$(dirname "$0")" && pwd); src=$here/..
py=/usr/bin/python3
limit=${ROA_BENCH_TIMEOUT:-300}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
have_tfgen=0
"$tfgen" roa --help 2>/dev/null | grep -q "tfgen roa" && have_tfgen=1  # a build without roa prints the main help

# timed OUT CMD...: runs CMD with the time limit, its stdout in OUT; prints the wall time or "> T s"
timed() {
  local out=$1; shift
  local t0 t1 rc
  t0=$(date +%s.%N)
  timeout "$limit" "$@" >"$out" 2>"$out.err"; rc=$?
  t1=$(date +%s.%N)
  if [ $rc -eq 124 ]; then echo "> $limit s"; elif [ $rc -ne 0 ]; then echo "failed ($rc)"; else $py -c "print(f'{$t1 - $t0:.2f} s')"; fi
}
# peer_gamma FILE: gamma (and beta) of the peer's JSON line
peer_gamma() {
  $py -c "import json,sys
try: j = json.load(open('$1'))
except Exception: print('-'); sys.exit()
g, b = j.get('gamma'), j.get('beta')
print('-' if g is None else f'{g:.6g}' + ('' if b is None else f' (beta {b:.4g})'))"
}
# tfgen_gamma FILE: the gamma of tfgen roa's printed line "certified: V < gamma with gamma = P/Q ..."
tfgen_gamma() {
  $py -c "import re,sys
from fractions import Fraction
m = re.search(r'(?:γ|gamma) = (-?[0-9./e+]+)', open('$1').read())
print(f'{float(Fraction(m.group(1))):.6g}' if m else '-')"
}
# ratio PEER TFGEN: PEER / TFGEN ("> Nx" when the peer was stopped at the limit)
ratio() { $py -c "import sys
a, b = sys.argv[1], sys.argv[2]
ok = lambda s: s.endswith(' s') and not s.startswith('>')
if ok(a) and ok(b): print(f'{float(a[:-2]) / float(b[:-2]):.1f}x')
elif a.startswith('> ') and ok(b): print(f'> {float(a[2:-2]) / float(b[:-2]):.1f}x')
else: print('-')" "$1" "$2"; }

# rounds FILE: the V-s rounds of tfgen roa's line "... N round(s) ..." ("" when none)
tfgen_rounds() { grep -o '[0-9]* round(s)' "$1" | head -1 | cut -d' ' -f1; }
peer_rounds() { $py -c "import json
try: print(json.load(open('$1')).get('iterations') or '')
except Exception: print('')"; }

# row NAME MODE PROBLEM [ARGS...]: one line of a table (MODE: "fixed V", "degree 4", "degree 6").
# For the V-s iteration also tfgen with --iterations at the peer's number of
# rounds (the same rounds: the two stopping rules differ).
row() {
  local name=$1 mode=$2 file=$3; shift 3
  local extra=()
  case $mode in "degree 4") extra=(--degree 4) ;; "degree 6") extra=(--degree 6) ;; esac
  local pt pg tt="-" tg="-" tr pr st="-" sr="-"
  pt=$(timed "$tmp/peer.json" $py "$here/roa_peer.py" "$file" "${extra[@]}" "${peer_extra[@]}" "$@")
  pg=$(peer_gamma "$tmp/peer.json")
  pr=$(peer_rounds "$tmp/peer.json")
  if [ $have_tfgen -eq 1 ]; then
    rm -rf "$tmp/out"
    tt=$(timed "$tmp/tfgen.txt" "$tfgen" roa "$file" "${extra[@]}" "$@" --out "$tmp/out")
    tg=$(tfgen_gamma "$tmp/tfgen.txt")
    tr=$(tfgen_rounds "$tmp/tfgen.txt")
    [ -n "$tr" ] && tt="$tt ($tr)"
    if [ ${#extra[@]} -gt 0 ] && [ -n "$pr" ]; then
      rm -rf "$tmp/out"
      st=$(timed "$tmp/tfgen_same.txt" "$tfgen" roa "$file" "${extra[@]}" "$@" --iterations "$pr" --out "$tmp/out")
      sr=$(ratio "$pt" "$st")
      st="$st ($(tfgen_rounds "$tmp/tfgen_same.txt"))"
    fi
  fi
  [ -n "$pr" ] && [ ${#extra[@]} -gt 0 ] && pt="$pt ($pr)"
  echo "| $name | $mode | $tt | $tg | $pt | $pg | $(ratio "${pt% (*}" "${tt% (*}") | $st | $sr |"
}

peer_extra=()  # more options of the peer alone (the third table: --form r1)
table_head() {
  echo "| $1 | V | tfgen roa (rounds) | gamma (tfgen, certified) | peer (rounds) | gamma (peer, float) | peer / tfgen | tfgen, the peer's rounds | peer / tfgen, same rounds |"
  echo "|---|---|---|---|---|---|---|---|---|"
}

[ $have_tfgen -eq 1 ] || echo "($tfgen has no roa command: the peer alone)"
if [ "${ROA_BENCH_EXAMPLES:-1}" != 0 ]; then
echo
table_head example
ex=$src/examples/roa
for e in vdp three_state; do
  [ -e "$ex/$e.json" ] || { echo "| $e | (no problem file on this branch: skipped) ||||||"; continue; }
  for mode in "fixed V" "degree 4" "degree 6"; do row "$e" "$mode" "$ex/$e.json"; done
done
[ -e "$ex/x1x2.json" ] && row x1x2 "fixed V" "$ex/x1x2.json" --V "x1^2 + x2^2"
if [ $have_tfgen -eq 1 ] && [ -e "$ex/x1x2_box.json" ]; then  # parameters: the peer has no Putinar multipliers
  tt=$(timed "$tmp/tfgen.txt" "$tfgen" roa "$ex/x1x2_box.json" --V "x1^2 + x2^2" --out "$tmp/out")
  echo "| x1x2_box | fixed V | $tt | $(tfgen_gamma "$tmp/tfgen.txt") | (the peer has no Putinar multipliers) | | | | |"
fi
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --decay 1 --out "$tmp/pendulum" >/dev/null 2>&1; then
  if [ $have_tfgen -eq 1 ]; then  # tfgen reads the header, the peer its manifest
    pt=$(timed "$tmp/peer.json" $py "$here/roa_peer.py" "$src/examples/convex/pendulum_poly.json" --controller "$tmp/pendulum/pendulum.json")
    tt=$(timed "$tmp/tfgen.txt" "$tfgen" roa "$src/examples/convex/pendulum_poly.json" --controller "$tmp/pendulum/pendulum.hpp" --out "$tmp/out")
    echo "| pendulum_poly | fixed V | $tt | $(tfgen_gamma "$tmp/tfgen.txt") | $pt | $(peer_gamma "$tmp/peer.json") | $(ratio "$pt" "$tt") | - | - |"
  else
    pt=$(timed "$tmp/peer.json" $py "$here/roa_peer.py" "$src/examples/convex/pendulum_poly.json" --controller "$tmp/pendulum/pendulum.json")
    echo "| pendulum_poly | fixed V | - | - | $pt | $(peer_gamma "$tmp/peer.json") | - | - | - |"
  fi
fi
fi
echo
table_head "ring, n"
for n in ${ROA_BENCH_RING:-2 3 4 5 6}; do
  $py "$here/roa_family.py" $n >"$tmp/ring$n.json"
  for mode in "fixed V" "degree 4" "degree 6"; do row "$n" "$mode" "$tmp/ring$n.json"; done
done

# The V-s iteration with the peer in tfgen's own formulation (roa_peer.py
# --form r1: (R1) in the V step too, the same multipliers, back-off and
# stopping rule): the same programs on both sides. ROA_BENCH_SAME_FORM=0
# leaves it out; ROA_BENCH_RING_R1 its ring sizes (default "2 3 4").
if [ "${ROA_BENCH_SAME_FORM:-1}" != 0 ]; then
  echo
  table_head "problem (peer: --form r1)"
  peer_extra=(--form r1)
  for e in vdp three_state; do
    for mode in "degree 4" "degree 6"; do row "$e" "$mode" "$src/examples/roa/$e.json"; done
  done
  for n in ${ROA_BENCH_RING_R1:-2 3 4}; do
    $py "$here/roa_family.py" $n >"$tmp/ring$n.json"
    for mode in "degree 4" "degree 6"; do row "ring $n" "$mode" "$tmp/ring$n.json"; done
  done
  peer_extra=()
fi
