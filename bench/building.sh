#!/usr/bin/env bash
# Building sweep benchmark (issue 5, docs/building.md), printed as Markdown:
# the full sweep of thesis Section 4.5 on the Taft record, 2 coordinates x 7
# cases (uncontrolled and c0 = d0 = g0 = 5..30) over the 54 s record, wall time
# of the whole tfbuild process (read the record, integrate, write report.md,
# report.json and the per-case CSV, gnuplot the figures), min and median of 5;
# then the same without CSV and figures, and on one thread. Goal: < 10 s.
# Usage: bench/building.sh [path/to/tfbuild]   (default build/runtime/tfbuild)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tfbuild=${1:-$root/build/runtime/tfbuild}
[ -x "$tfbuild" ] || { echo "building.sh: $tfbuild is not executable" >&2; exit 1; }
record=$root/../shared/data/ground-motions/RSN15_KERN_TAF021.AT2
[ -f "$record" ] || { echo "building.sh: no $record" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sweep=(--record "$record" --coords both --gains 5,10,15,20,25,30 --quiet)

stat_min() { printf '%s\n' "$@" | sort -g | head -1; }
stat_median() {
  printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1}
    END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'
}
# time_runs LABEL ARGS...: 5 runs; prints a table row
time_runs() {
  local label=$1 walls=() sweeps=()
  shift
  for _ in 1 2 3 4 5; do
    rm -rf "$tmp/out"
    local t0 t1
    t0=$(date +%s.%N)
    "$tfbuild" "${sweep[@]}" --out "$tmp/out" "$@"
    t1=$(date +%s.%N)
    walls+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')")
    sweeps+=("$(jq '.timing.sweep_seconds' "$tmp/out/report.json")")
  done
  local steps ok
  steps=$(jq '[.cases[].steps] | add' "$tmp/out/report.json")
  ok=$(jq '[.cases[].ok] | all' "$tmp/out/report.json")
  [ "$ok" = true ] || { echo "building.sh: a run failed: $label" >&2; exit 1; }
  printf '| %s | %.2f | %.2f | %.2f | %.2f | %s | < 10 s |\n' "$label" "$(stat_min "${walls[@]}")" \
    "$(stat_median "${walls[@]}")" "$(stat_min "${sweeps[@]}")" "$(stat_median "${sweeps[@]}")" "$steps"
}

echo "Machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | sed -E 's/.*: //'), $(c++ --version | head -1); load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "Command: \`tfbuild ${sweep[*]/$record/RSN15_KERN_TAF021.AT2} --out DIR\` (+ the options in the first column); 5 runs each."
echo
echo "| variant | wall s, min | wall s, median | sweep s, min | sweep s, median | RK4 steps | goal |"
echo "|---|---|---|---|---|---|---|"
time_runs "default (CSV, figures, all cores)"
time_runs "--no-csv --no-plots" --no-csv --no-plots
time_runs "--no-csv --no-plots --threads 1" --no-csv --no-plots --threads 1
echo
jq -r '"Substeps per case (relative): " + ([.cases[] | select(.coords == "relative") | "\(.gain // "uncontrolled"): \(.substeps)"] | join(", "))' "$tmp/out/report.json"
