#!/usr/bin/env bash
# First-run benchmark of tfsim (cold compile cache: generate, compile the
# controller with its Jacobian, run, plot), printed as a Markdown table: for
# n = rho = 3, 4, 5, the settings side by side: the compiler (g++, clang++),
# the bodies (TFGEN_PART_LINES=0: one function each; the default: a body of
# more than 1000 assignments in part functions of 200) and the Jacobian
# (emitted derivative code, or forward-mode differentiation of eval at run
# time; TFGEN_FORWARD_ABOVE: forward above that many temporaries of eval,
# the default 500).
# Columns: wall of the whole command; CPU (user + sys of tfsim and the
# compiler: on a loaded machine closer to what an idle one would take);
# tfsim's own compile time (summary.json); peak RSS (the largest of tfsim and
# the compiler); eval and jacobian per call from the compiled object
# (bench/compile_eval.cpp, best of 5 rounds); the 1-minute load average when
# the run started.
# Usage: bench/compile.sh [path/to/tfsim]   (default build/runtime/tfsim)
#   NS="3 4" runs fewer sizes; ONLY=REGEX only the settings whose label
#   matches (e.g. ONLY=default); LIMIT=600 is the time limit of one run in
#   seconds (a run past it is shown as "> LIMIT").
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tfsim=${1:-$root/build/runtime/tfsim}
[ -x "$tfsim" ] || { echo "compile.sh: $tfsim is not executable" >&2; exit 1; }
ns=${NS:-3 4 5}
limit=${LIMIT:-600}
only=${ONLY:-.}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c++ -std=c++17 -O2 "$root/bench/compile_eval.cpp" -o "$tmp/compile_eval" -ldl

# The loop of each size: the plant of issue's n = rho = 4 command, extended.
declare -A plant=([3]="b0=2,a2=1,a1=-1,a0=0.5" [4]="b0=2,a3=1,a2=0,a1=-1,a0=0.5" [5]="b0=2,a4=1,a3=0,a2=0,a1=-1,a0=0.5")
declare -A k=([3]="3,3,1" [4]="4,6,4,1" [5]="5,10,10,5,1")
# n = rho = 5 at kappa = 0.5 from theta_hat(0) = 0 leaves the bound on |u|
# at t = 0.08 s whatever the integrator; kappa = 0.1 from the true theta runs
# the 5 s.
declare -A gains=([3]="kappa=0.5" [4]="kappa=0.5" [5]="kappa=0.1")
declare -A init=([3]="" [4]="" [5]="theta_hat[1]=2,theta_hat[2]=1,theta_hat[3]=0,theta_hat[4]=0,theta_hat[5]=-1,theta_hat[6]=0.5,rho_hat=0.5")
# label | compiler (empty: tfsim's choice) | TFGEN_PART_LINES (0: one function; empty: the default,
# parts of 200 for a body of more than 1000 assignments) | TFGEN_FORWARD_ABOVE
# (0: forward mode always; 1000000000: the emitted Jacobian always; empty: the
# default, forward above 500 temporaries)
emitted=1000000000
settings=("g++, one function, emitted jacobian|g++|0|$emitted" "g++, parts, emitted jacobian|g++||$emitted"
          "clang++, parts, emitted jacobian (before)|clang++||$emitted"
          "g++, parts, forward-mode jacobian|g++||0" "clang++, parts, forward-mode jacobian|clang++||0"
          "the default (no --cxx)|||")
echo "| n = ρ | compiler, bodies, jacobian | first run, wall s | CPU s | compile s | peak RSS MB | eval µs | jacobian µs | load |"
echo "|---|---|---|---|---|---|---|---|---|"
for n in $ns; do
  for s in "${settings[@]}"; do
    IFS='|' read -r label cxx lines above <<<"$s"
    [[ $label =~ $only ]] || continue
    rm -rf "$tmp/cache" "$tmp/out"
    load=$(cut -d' ' -f1 /proc/loadavg)
    extra=(); [ -z "$cxx" ] || extra=(--cxx "$cxx")
    [ -z "${init[$n]}" ] || extra+=(--init "${init[$n]}")
    set +e
    TFGEN_PART_LINES=$lines TFGEN_FORWARD_ABOVE=$above timeout "$limit" /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" \
      "$tfsim" --n "$n" --rho "$n" --plant "${plant[$n]}" --gains "${gains[$n]}" --k "${k[$n]}" --t-end 5 \
      "${extra[@]}" --cache "$tmp/cache" --out "$tmp/out" --quiet >/dev/null 2>"$tmp/err"
    rc=$?
    set -e
    # Exit 1 with a summary is a finished run whose verdict is not OK (a bound).
    if { [ $rc -ne 0 ] && { [ $rc -ne 1 ] || [ ! -s "$tmp/out/summary.json" ]; }; } || [ ! -s "$tmp/time" ]; then
      why="> $limit"; [ $rc -eq 124 ] || why="failed (exit $rc: $(head -c 80 "$tmp/err"))"
      echo "| $n | $label | $why | — | — | — | — | — | $load |"
      continue
    fi
    read -r wall user sys rss < <(tail -1 "$tmp/time")  # after "Command exited with non-zero status 1"
    compile=$(grep -m1 '"compile_seconds": ' "$tmp/out/summary.json" | sed -E 's/.*": ([^,]*),?$/\1/')
    read -r e j < <("$tmp/compile_eval" "$(find "$tmp/cache" -name '*.so' | head -1)" 100)
    printf '| %s | %s | %.1f | %.1f | %.1f | %d | %s | %s | %s |\n' "$n" "$label" "$wall" "$(echo "$user + $sys" | bc)" \
      "$compile" $((rss / 1024)) "$e" "$j" "$load"
  done
done
