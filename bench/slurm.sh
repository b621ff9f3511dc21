#!/usr/bin/env bash
# The Slurm job array against GNU parallel (docs/scale-out.md,
# docs/benchmarks.md "Sweeps under Slurm"): the same 4 shards of a sweep
# and their merge, once as `parallel` on this machine (as many jobs as
# cores, then tfsim merge) and once through scripts/slurm_sweep.sbatch on a
# one-node cluster of this machine (scripts/slurm_local.sh: as many tasks
# at once as cores; the merge an afterok job). Wall times of the shards (the
# array: from sbatch to the last task's end, seen by polling squeue every
# 0.1 s), of the merge (from there to the merge job's end) and in all, best
# of REPS (default 2), and that both merged reports are the same bytes. The
# first row is an empty sweep (4 x `true` and a `true` merge): the engines'
# own cost. The compile cache is warm (one shard run before the timings).
# Usage: bench/slurm.sh [build dir] [reps]   (prints Markdown)
set -euo pipefail
build=$(realpath "${1:-build}"); reps=${2:-2}
here=$(cd "$(dirname "$0")" && pwd); src=$(dirname "$here")
py=/usr/bin/python3
tfsim=$build/runtime/tfsim
tmp=$(mktemp -d)
# shellcheck source=../scripts/slurm_local.sh
. "$src/scripts/slurm_local.sh"
trap 'slurm_local_stop; rm -rf "$tmp"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
export TFGEN_CACHE_DIR=$tmp/cache
slurm_local_start
cd "$tmp"
"$build/codegen/tfgen" sos "$src/examples/convex/ex6_4.json" --out ctl >/dev/null

now() { date +%s.%N; }
jobs_final() {  # ID...: every job (every task of an array) has ended
  local s; s=$(for j in "$@"; do squeue -h --states=all -j "$j" -o %T; done)
  [ -n "$s" ] && ! echo "$s" | grep -qvE '^(COMPLETED|FAILED|CANCELLED|TIMEOUT|OUT_OF_MEMORY|NODE_FAIL)$'
}
until_final() { until jobs_final "$@"; do sleep 0.1; done; }
all_completed() { ! for j in "$@"; do squeue -h --states=all -j "$j" -o %T; done | grep -qv '^COMPLETED$'; }

# parallel_run [setsid] SWEEP...: "SHARDS MERGE" seconds; the report in par.out.
# With setsid, each shard in a session of its own (setsid -w), as Slurm's tasks are.
parallel_run() {
  local pre=()
  [ "$1" = setsid ] && { pre=(setsid -w); shift; }
  rm -rf out out.shards par.out
  local t0 t1 t2; t0=$(now)
  parallel --will-cite --halt now,fail=1 "${pre[@]}" "$TFSIM" "$@" --shard {}/4 --out out.shards/{} --quiet ::: 1 2 3 4
  t1=$(now)
  if [ "$TFSIM" != true ]; then "$tfsim" merge --out out out.shards/{1,2,3,4} >/dev/null; mv out par.out; fi
  t2=$(now)
  echo "$t1 - $t0" "$t2 - $t1"
}
# slurm_run SWEEP...: "ARRAY MERGE" seconds; the report in sl.out.
slurm_run() {
  rm -rf out out.shards sl.out slurm-*.out
  local t0 t1 t2 line a m; t0=$(now)
  line=$(OUT=out SHARDS=4 bash "$src/scripts/slurm_sweep.sbatch" submit "$@")
  a=$(echo "$line" | sed -n 's/^submitted array \([0-9]*\) .* and merge \([0-9]*\) into .*/\1/p')
  m=$(echo "$line" | sed -n 's/^submitted array \([0-9]*\) .* and merge \([0-9]*\) into .*/\2/p')
  until_final "$a"; t1=$(now)
  until_final "$m"; t2=$(now)
  all_completed "$a" "$m" || { echo "slurm: a job failed: $line" >&2; tail -n 5 slurm-*.out >&2; exit 1; }
  rm -rf sl.out; [ "$TFSIM" = true ] || mv out sl.out
  echo "$t1 - $t0" "$t2 - $t1"
}
# row LABEL SWEEP...: best of $reps of each engine, taken in turn; one line per engine.
row() {
  local label=$1; shift
  local p q s pb="" qb="" sb="" r
  # The compile cache warm for all (the controller and plant of the sweep).
  if [ "$TFSIM" != true ]; then "$TFSIM" "$@" --shard 1/4 --out warm --quiet; rm -rf warm; fi
  for ((r = 0; r < reps; r++)); do
    p=$(parallel_run "$@"); pb="$pb$p;"
    s=$(slurm_run "$@"); sb="$sb$s;"
    q=$(parallel_run setsid "$@"); qb="$qb$q;"
  done
  local same="" n
  if [ "$TFSIM" != true ]; then
    n=$($py "$src/tests/same_tree.py" par.out sl.out) && same="$n files" || { echo "merged reports differ: $n" >&2; exit 1; }
  fi
  $py - "$label" "$pb" "$qb" "$sb" "$same" <<'EOF'
import sys
label, pb, qb, sb, same = sys.argv[1:]
def best(runs):  # "t1 - t0 t2 - t1;..." -> the run of least total wall time: (shards, merge)
    out = []
    for r in filter(None, runs.split(";")):
        w = r.split()
        out.append((float(w[0]) - float(w[2]), float(w[3]) - float(w[5])))
    return min(out, key=sum)
p = best(pb)
for name, runs in (("GNU parallel", pb), ("GNU parallel, setsid -w", qb), ("Slurm array + afterok merge", sb)):
    e = best(runs)
    print(f"| {label} | {name} | {e[0]:.2f} | {e[1]:.2f} | {sum(e):.2f} | {sum(e) / sum(p):.2f}x | {same} |")
EOF
}

echo "| sweep (4 shards) | engine | shards s | merge s | total s | / GNU parallel | merged reports equal |"
echo "|---|---|---|---|---|---|---|"
export TFSIM=true
row "empty (true)" x
export TFSIM=$tfsim
row "basin: Example 6.4, 20000 samples, t_end 40" state "$src/examples/convex/ex6_4.json" --controller ctl/ex6_4.hpp \
  --basin x1=-3:3,x2=-3:3 --samples 20000 --seed 1 --t-end 40 --threads 1 --no-plots
row "sensitivity: n = rho = 3, 4 gains, t_end 10" --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 \
  --gains kappa=0.5,1,1.5,2 --t-end 10 --report sensitivity --no-plots
