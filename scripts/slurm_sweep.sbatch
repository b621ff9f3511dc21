#!/usr/bin/env bash
# A tfsim sweep as a Slurm job array, and the merge after it (docs/scale-out.md).
#
#   [SHARDS=N] [OUT=DIR] [TFSIM=tfsim] bash scripts/slurm_sweep.sbatch submit [SWEEP...]
#
# submits the array of N tasks (default 16) and a merge job that waits for
# every task to succeed (--dependency=afterok). SWEEP is the tfsim command
# without --shard and --out (default: the building Monte Carlo below); task
# I runs
#
#   $TFSIM SWEEP... --shard I/N --out $OUT.shards/I
#
# and the merge `$TFSIM merge --out $OUT $OUT.shards/1 ... $OUT.shards/N`.
# Submit from the directory the sweep's paths are relative to: the tasks and
# the merge run there and read the same inputs (the problem file, the
# controller header, the record). The environment (TFSIM, OUT, SHARDS,
# TFGEN_CACHE_DIR, PATH) goes with the jobs (sbatch --export=ALL). To rerun a
# failed task I, then merge by hand:
#   SHARDS=N OUT=DIR sbatch --array=I scripts/slurm_sweep.sbatch SWEEP...
#   SHARDS=N OUT=DIR bash scripts/slurm_sweep.sbatch merge
# --time: the default sweep's draws cost about 15 s each on one busy core
# (docs/scale-out.md, "What a shard costs"): 2.6 hours per shard of 16.
# Set it for your sweep.
#SBATCH --job-name=tfsim-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=06:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

export TFSIM=${TFSIM:-tfsim}
export OUT=${OUT:-runs/building-mc}
export SHARDS=${SHARDS:-16}
[[ "$SHARDS" =~ ^0*[1-9][0-9]*$ ]] || { echo "slurm_sweep: error: SHARDS='$SHARDS' is not a whole number >= 1" >&2; exit 2; }
SHARDS=$((10#$SHARDS))

mode=task
case "${1:-}" in submit|merge) mode=$1; shift ;; esac
if [ $# -gt 0 ]; then
  SWEEP=("$@")
else
  # The building Monte Carlo of Section 4.4.2: 10^4 structures on the synthetic record.
  SWEEP=(building --monte-carlo 10000 --seed 1 --threads 1)
fi
# Other sweeps, as arguments:
#  the basin of Example 6.4 (tfgen sos examples/convex/ex6_4.json --out build/ex6_4 first):
#   state examples/convex/ex6_4.json --controller build/ex6_4/ex6_4.hpp --basin x1=-3:3,x2=-3:3
#   --samples 1000000 --seed 1 --t-end 40 --threads 1
#  the sensitivity report over gains (one run per item; no --threads):
#   --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.25,0.5,1,1.5,2,2.5,3
#   --t-end 10 --report sensitivity

case $mode in
  submit)
    # The array, then the merge once every task has succeeded (afterok); a
    # failed task makes the dependency one that is never satisfied, and
    # --kill-on-invalid-dep cancels the merge instead of leaving it pending.
    array=$(sbatch --parsable --array=1-"$SHARDS" "$0" "${SWEEP[@]}")
    array=${array%%;*}  # --parsable prints ID or ID;CLUSTER
    merge=$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
      --job-name=tfsim-merge --cpus-per-task=1 --output="slurm-%j-merge.out" \
      --wrap "exec bash $(printf %q "$0") merge")
    merge=${merge%%;*}
    echo "submitted array $array ($SHARDS shards into $OUT.shards) and merge $merge into $OUT"
    ;;
  merge)
    shards=()
    for ((i = 1; i <= SHARDS; i++)); do shards+=("$OUT.shards/$i"); done
    exec "$TFSIM" merge --out "$OUT" "${shards[@]}"
    ;;
  task)
    if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
      echo "slurm_sweep: error: not a task of a job array (SLURM_ARRAY_TASK_ID unset): use bash $0 submit" >&2; exit 2
    fi
    exec "$TFSIM" "${SWEEP[@]}" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
      --out "$OUT.shards/$SLURM_ARRAY_TASK_ID" --quiet
    ;;
esac
