#!/usr/bin/env bash
# Generation benchmark: wall time and peak memory of `tfgen` for m = 0,
# rho = 1..6 (best of 3 runs, whole process), plus emitted operation counts.
# Usage: bench/generation.sh [path/to/tfgen]   (prints a Markdown table)
set -euo pipefail
tfgen=${1:-build/codegen/tfgen}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| n = rho | wall time (s), best of 3 | peak RSS (MiB) | DAG nodes | temporaries | ops, all outputs | ops, u + update laws | growth of the latter | header (KiB) |"
echo "|---|---|---|---|---|---|---|---|---|"
prev=""
for r in 1 2 3 4 5 6; do
  best=""; mem=""
  for rep in 1 2 3; do
    t0=$(date +%s.%N)
    /usr/bin/time -f "%M" -o "$tmp/time" "$tfgen" --n $r --rho $r --out "$tmp/out"
    t1=$(date +%s.%N)
    secs=$(awk "BEGIN{printf \"%.4f\", $t1 - $t0}")
    read -r kb < "$tmp/time"
    if [ -z "$best" ] || awk "BEGIN{exit !($secs < $best)}"; then best=$secs; fi
    mem=$kb
  done
  stats=$("$tfgen" --n $r --rho $r --out "$tmp/out" --stats)  # untimed
  get() { echo "$stats" | sed -E "s/.*\"$1\": ([0-9.]+).*/\1/"; }
  ops=$(get ops_u_update)
  growth="-"; [ -n "$prev" ] && growth=$(awk "BEGIN{printf \"%.1fx\", $ops/$prev}")
  prev=$ops
  printf "| %d | %s | %.0f | %s | %s | %s | %s | %s | %.0f |\n" $r "$best" "$(awk "BEGIN{print $mem/1024}")" \
    "$(get dag_nodes)" "$(get temporaries)" "$(echo "$stats" | sed -E 's/.*"ops": ([0-9]+).*/\1/')" "$ops" "$growth" \
    "$(awk "BEGIN{print $(get header_bytes)/1024}")"
done
