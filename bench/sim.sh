#!/usr/bin/env bash
# Simulation benchmark of `tfsim` (issue 3), printed as Markdown:
#  1. simulated seconds per wall second of the integration loop
#     (run.sim_seconds_per_wall_second in summary.json) for the n = rho = 3
#     loop: RK4 at dt = 1e-3 for three output intervals (best and median of 7),
#     and the adaptive default (Dormand-Prince) at kappa = 0.5 and 2 (best of 5);
#  2. cold (empty cache: generate + compile) and warm (cache hit) start of the
#     whole process, wall time around the command (min and median of 5).
# Usage: bench/sim.sh [path/to/tfsim]   (default build/runtime/tfsim)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tfsim=${1:-$root/build/runtime/tfsim}
[ -x "$tfsim" ] || { echo "sim.sh: $tfsim is not executable" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

loop=(--n 3 --rho 3 --known a0=0 --plant "b0=1,a2=1,a1=5")
common=(--no-plots --quiet)
rk4=("${loop[@]}" --gains kappa=0.5 --integrator rk4 --dt 1e-3 --t-end 200 "${common[@]}")
warmcache=$tmp/cache   # shared by the throughput runs: compiled once, then hit

# get KEY FILE: the number after "KEY": in summary.json (keys used are unique)
get() {
  local v
  v=$(grep -m1 -E "\"$1\": " "$2" | sed -E 's/.*": ([^,]*),?$/\1/')
  [ -n "$v" ] || { echo "sim.sh: no \"$1\" in $2" >&2; exit 1; }
  echo "$v"
}
# max / median of the numbers given as arguments
stat_max() { printf '%s\n' "$@" | sort -g | tail -1; }
stat_min() { printf '%s\n' "$@" | sort -g | head -1; }
stat_median() {
  printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1}
    END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'
}
# run ARGS...: tfsim into $tmp/out with the shared cache; fails if not "ok"
run() {
  rm -rf "$tmp/out"
  "$tfsim" "$@" --out "$tmp/out" --cache "$warmcache"
  local status
  status=$(grep -m1 '"status": ' "$tmp/out/summary.json" | sed -E 's/.*": "([^"]*)".*/\1/')
  [ "$status" = ok ] || { echo "sim.sh: status \"$status\" for: tfsim $*" >&2; exit 1; }
}

echo "Machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | sed -E 's/.*: //'), $(c++ --version | head -1)"
echo
echo "Commands (each with \`--out DIR --cache DIR\`):"
echo
echo "    tfsim ${rk4[*]} --sample S      # S = 0.01 (default), 0.001, 1; 7 runs each"
echo "    tfsim ${loop[*]} --gains kappa=0.5 --t-end 20 ${common[*]}   # adaptive, 5 runs"
echo "    tfsim ${loop[*]} --gains kappa=2 --t-end 4 ${common[*]}      # adaptive, 5 runs"
echo "    tfsim ${loop[*]} --gains kappa=0.5 --t-end 4 ${common[*]}    # cold (fresh mktemp -d cache) then warm (same cache), 5 pairs"
echo

run "${loop[@]}" --gains kappa=0.5 --integrator rk4 --t-end 1 "${common[@]}"   # untimed: fills the cache

echo "| loop | output every | runs | sim s per wall s, best | median | steps | evaluations | goal |"
echo "|---|---|---|---|---|---|---|---|"
for s in 0.01 0.001 1; do
  vals=()
  for _ in 1 2 3 4 5 6 7; do
    run "${rk4[@]}" --sample $s
    vals+=("$(get sim_seconds_per_wall_second "$tmp/out/summary.json")")
  done
  best=$(stat_max "${vals[@]}"); med=$(stat_median "${vals[@]}")
  met=$(awk "BEGIN{print ($best > 2000) ? \"> 2000: met\" : \"> 2000: not met\"}")
  case $s in 0.01) label="10 ms (default)";; 0.001) label="1 ms";; 1) label="1 s";; esac
  steps=$(get steps "$tmp/out/summary.json"); evals=$(get evaluations "$tmp/out/summary.json")
  printf "| RK4, dt = 1e-3, kappa = 0.5, 200 s | %s | 7 | %.0f | %.0f | %s | %s | %s |\n" "$label" "$best" "$med" "$steps" "$evals" "$met"
done
for kt in "0.5 20" "2 4"; do
  read -r kappa tend <<< "$kt"
  vals=()
  for _ in 1 2 3 4 5; do
    run "${loop[@]}" --gains "kappa=$kappa" --t-end "$tend" "${common[@]}"
    vals+=("$(get sim_seconds_per_wall_second "$tmp/out/summary.json")")
  done
  steps=$(get steps "$tmp/out/summary.json"); evals=$(get evaluations "$tmp/out/summary.json")
  printf "| Dormand-Prince (default), kappa = %s, %s s | 10 ms (default) | 5 | %.0f | %.0f | %s | %s | - |\n" "$kappa" "$tend" \
    "$(stat_max "${vals[@]}")" "$(stat_median "${vals[@]}")" "$steps" "$evals"
done
echo

# Start-up: whole process, wall time from date +%s.%N around the command.
start=("${loop[@]}" --gains kappa=0.5 --t-end 4 "${common[@]}")
# timed CACHE EXPECTED_HIT: sets $secs (wall) and $compile (compile_seconds)
timed() {
  rm -rf "$tmp/out"
  local t0 t1 hit
  t0=$(date +%s.%N)
  "$tfsim" "${start[@]}" --out "$tmp/out" --cache "$1"
  t1=$(date +%s.%N)
  hit=$(get cache_hit "$tmp/out/summary.json")
  if [ "$hit" != "$2" ]; then
    echo "sim.sh: expected \"cache_hit\": $2, got \"cache_hit\": $hit (cache $1)" >&2
    exit 1
  fi
  secs=$(awk "BEGIN{printf \"%.3f\", $t1 - $t0}")
  compile=$(get compile_seconds "$tmp/out/summary.json")
}
cold=(); warm=(); comp=()
for _ in 1 2 3 4 5; do
  c=$(mktemp -d "$tmp/cold.XXXXXX")   # fresh, empty cache
  timed "$c" false; cold+=("$secs"); comp+=("$compile")
  timed "$c" true; warm+=("$secs")
done
echo "| start (whole process, t_end = 4 s, adaptive) | wall s, min of 5 | median of 5 | compile_seconds (summary.json), min / median |"
echo "|---|---|---|---|"
printf "| cold (fresh cache: generate + compile) | %.3f | %.3f | %.3f / %.3f |\n" "$(stat_min "${cold[@]}")" \
  "$(stat_median "${cold[@]}")" "$(stat_min "${comp[@]}")" "$(stat_median "${comp[@]}")"
printf "| warm (same cache: \"cache_hit\": true) | %.3f | %.3f | - |\n" "$(stat_min "${warm[@]}")" "$(stat_median "${warm[@]}")"
