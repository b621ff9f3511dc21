#!/usr/bin/env bash
# A tfsim sweep as a Slurm job array, and the merge after it (docs/scale-out.md).
#
#   bash scripts/slurm_sweep.sbatch submit   # submits the array and the merge that waits for it
#
# Under Slurm (the array's tasks) it runs shard $SLURM_ARRAY_TASK_ID of
# $SLURM_ARRAY_TASK_COUNT into $OUT.shards/I; the merge job writes $OUT.
# Edit SWEEP (the command without --shard and --out: every shard must get
# the same one, or merge refuses them), OUT, and the --array size below.
# Run it from the directory the sweep's paths are relative to (the merge
# reads the same inputs: the problem file, the controller header, the record).
#SBATCH --job-name=tfsim-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

TFSIM=${TFSIM:-tfsim}
OUT=${OUT:-runs/building-mc}
# The building Monte Carlo of Section 4.4.2: 10^4 structures on the synthetic record.
SWEEP=(building --monte-carlo 10000 --seed 1 --threads 1)
# The basin of Example 6.4 (tfgen sos examples/convex/ex6_4.json --out build/ex6_4 first):
# SWEEP=(state examples/convex/ex6_4.json --controller build/ex6_4/ex6_4.hpp --basin x1=-3:3,x2=-3:3
#        --samples 1000000 --seed 1 --t-end 40 --threads 1)
# The sensitivity report over gains (one run per item; no --threads):
# SWEEP=(--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.25,0.5,1,1.5,2,2.5,3
#        --t-end 10 --report sensitivity)

if [ "${1:-}" = submit ]; then
  # The array, then the merge once every task has succeeded (afterok).
  array=$(sbatch --parsable "$0")
  sbatch --dependency=afterok:"$array" --job-name=tfsim-merge --output="slurm-%j-merge.out" \
    --wrap "$TFSIM merge --out '$OUT' '$OUT.shards'/*"
  echo "submitted shards $array and their merge into $OUT"
  exit 0
fi

: "${SLURM_ARRAY_TASK_ID:?run me with sbatch (or: bash $0 submit)}"
"$TFSIM" "${SWEEP[@]}" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out "$OUT.shards/$SLURM_ARRAY_TASK_ID" --quiet
