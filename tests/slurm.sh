#!/usr/bin/env bash
# The Slurm job array of docs/scale-out.md on a one-node cluster of this
# machine (scripts/slurm_local.sh: munged, slurmctld and slurmd started here,
# as the current user, root or not, and stopped by their process ids on
# every exit path). scripts/slurm_sweep.sbatch submits a basin sweep (tfsim
# state --basin, Example 7.3 over two parameter values) and a sensitivity
# report over gains, each as an array of 4 shards and an afterok merge: every
# task and the merge complete, and the merged reports are the unsharded ones
# byte for byte (tests/same_tree.py). A task that fails leaves the merge
# cancelled and no report; that task rerun alone (sbatch --array=I) and the
# merge by hand give the unsharded bytes again. A bad SHARDS, and the
# script outside an array, exit 2 with one line.
set -u
unset TFSIM OUT SHARDS  # the script's settings: only those the test gives
tfgen=$(realpath "$1"); tfsim=$(realpath "$2"); src=$(realpath "$3")
py=/usr/bin/python3
wait_max=${TFGEN_SLURM_TIMEOUT:-300}  # s for the jobs of one step; then the logs and FAIL
tmp=$(mktemp -d)
# shellcheck source=../scripts/slurm_local.sh
. "$src/scripts/slurm_local.sh"
cleanup() { slurm_local_stop; rm -rf "$tmp"; }
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
export TFGEN_CACHE_DIR=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
sbatch_script=$src/scripts/slurm_sweep.sbatch
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }

slurm_local_start || { echo "FAIL: the one-node Slurm cluster did not start (above)"; exit 1; }
ok "cluster of one node up: $(grep '^NodeName=' "$SLURM_CONF")"

# Job ids from slurm_sweep.sbatch's line "submitted array A (...) and merge M into OUT".
submit() {  # OUT SWEEP...: prints "A M"
  local out=$1; shift
  local line
  line=$(OUT=$out SHARDS=4 TFSIM=${TFSIM:-$tfsim} bash "$sbatch_script" submit "$@") || return 1
  echo "$line" >&2
  echo "$line" | sed -n 's/^submitted array \([0-9]*\) .* and merge \([0-9]*\) into .*/\1 \2/p'
}

# states ID...: the state of every job and array task, one a line ("ID STATE").
states() { local j; for j in "$@"; do squeue -h --states=all -j "$j" -o "%i %T"; done; }
final() {  # ID...: every job (every task of an array) has ended
  local s; s=$(states "$@") || return 1
  [ -n "$s" ] && ! echo "$s" | grep -qvE ' (COMPLETED|FAILED|CANCELLED|TIMEOUT|OUT_OF_MEMORY|NODE_FAIL|BOOT_FAIL|DEADLINE|PREEMPTED)$'
}
# wait_jobs ID...: until every job has ended; after $wait_max s the logs and 1.
wait_jobs() {
  slurm_local_wait "$wait_max" final "$@" && return 0
  echo "jobs $* not done after $wait_max s:"; states "$@"
  slurm_local_logs; tail -n 20 slurm-*.out 2>/dev/null
  return 1
}
# completed ARRAY MERGE: the 4 tasks and the merge ended COMPLETED with exit code 0.
completed() {
  local n c
  n=$(states "$1" | grep -c ' COMPLETED$')
  c=$(scontrol -o show job "$2" | grep -oE '(JobState|ExitCode)=[^ ]*' | tr '\n' ' ')
  [ "$n" -eq 4 ] && [ "$c" = "JobState=COMPLETED ExitCode=0:0 " ] && return 0
  echo "tasks completed: $n of 4; merge: $c"; states "$1" "$2"; tail -n 5 slurm-*.out
  return 1
}

work=$tmp/work; mkdir -p "$work"; cd "$work" || exit 1
# Bad SHARDS, and a task run outside an array: exit 2, one line, nothing submitted.
for v in 0 00 x -1 1.5 "1 2"; do
  SHARDS=$v bash "$sbatch_script" submit >o 2>e; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <e)" -eq 1 ] && grep -q "SHARDS='$v' is not a whole number" e \
    && ok "SHARDS='$v': exit 2, $(cat e)" || bad "SHARDS='$v': rc $rc: $(cat e)"
done
env -u SLURM_ARRAY_TASK_ID bash "$sbatch_script" >o 2>e; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <e)" -eq 1 ] && grep -q "not a task of a job array" e \
  && ok "outside an array: exit 2, $(cat e)" || bad "outside an array: rc $rc: $(cat e)"
[ -z "$(squeue -h --states=all)" ] || bad "a refused submit submitted: $(squeue --states=all)"
"$tfgen" sos "$src/examples/convex/ex7_3.json" --out ctl >/dev/null || bad "tfgen sos ex7_3"
# The sweeps, with paths relative to $work (the directory they are submitted from).
basin=(state "$src/examples/convex/ex7_3.json" --controller ctl/ex7_3.hpp --param p=0.7,1.3 --basin x1=-2:2,x2=-2:2
       --samples 100 --seed 5 --t-end 20 --threads 1)
sens=(--n 2 --rho 2 --known a0=0 --plant b0=1,a1=3 --plant b0=1,a1=-1 --gains kappa=0.5,1 --t-end 2 --report sensitivity)
# The unsharded reports, into the --out the merges get (the report names it), then aside.
for s in basin sens; do
  eval "cmd=(\"\${$s[@]}\")"
  "$tfsim" "${cmd[@]}" --out "$s" --quiet >"$s.log" 2>&1 || bad "$s: unsharded run failed: $(tail -2 "$s.log")"
  mv "$s" "$s.ref"
done

# 1. Both sweeps as arrays of 4 with their afterok merges, at once.
t0=$(date +%s%N)
read -r ba bm < <(submit basin "${basin[@]}") && read -r sa sm < <(submit sens "${sens[@]}") \
  || { bad "submit failed"; exit 1; }
[ -n "$ba" ] && [ -n "$sm" ] || { bad "no job ids in slurm_sweep.sbatch's line"; exit 1; }
wait_jobs "$ba" "$bm" "$sa" "$sm" || { bad "the arrays and merges did not end"; exit 1; }
t1=$(date +%s%N)
for s in basin sens; do
  [ $s = basin ] && ids="$ba $bm" || ids="$sa $sm"
  # shellcheck disable=SC2086
  completed $ids && ok "$s: array $ids: 4 tasks and the afterok merge completed (all in $(( (t1 - t0) / 1000000 )) ms)" \
    || bad "$s: a task or the merge did not complete"
  for i in 1 2 3 4; do
    $py -c "import json,sys; j=json.load(open('$s.shards/$i/shard.json')); sys.exit(0 if (j['shard'], j['shards']) == ($i, 4) else 1)" 2>/dev/null \
      || bad "$s: $s.shards/$i/shard.json is not shard $i/4"
  done
  n=$($py "$src/tests/same_tree.py" "$s.ref" "$s") && ok "$s: merged under Slurm = the unsharded run, $n files byte for byte" \
    || bad "$s: merged != unsharded: $n"
done
[ "$(ls slurm-"$ba"_*.out | wc -l)" -eq 4 ] && [ -e "slurm-$bm-merge.out" ] && ok "the tasks' and the merge's output files" \
  || bad "slurm-${ba}_I.out (4) and slurm-$bm-merge.out expected: $(ls slurm-*)"

# 2. Task 3 fails (a tfsim that exits 1 there): the merge is cancelled, no
# report. The same OUT as above (the report names it): the first one aside.
mv basin basin.first; mv basin.shards basin.shards.first
cat >flaky <<EOF
#!/bin/sh
[ "\$SLURM_ARRAY_TASK_ID" = 3 ] && { echo "task 3 fails" >&2; exit 1; }
exec "$tfsim" "\$@"
EOF
chmod +x flaky
read -r fa fm < <(TFSIM=$work/flaky submit basin "${basin[@]}") || bad "submit failed"
wait_jobs "$fa" "$fm" || exit 1
st=$(states "$fa" "$fm" | sort | tr '\n' ' ')
[ "$st" = "${fa}_1 COMPLETED ${fa}_2 COMPLETED ${fa}_3 FAILED ${fa}_4 COMPLETED $fm CANCELLED " ] && [ ! -e basin ] \
  && ok "task 3 failed: the merge was cancelled (afterok), no report: $st" \
  || bad "a failed task: expected tasks 1, 2, 4 COMPLETED, 3 FAILED, the merge CANCELLED and no report, got: $st $(ls -d basin 2>/dev/null)"
# Task 3 rerun alone (docs/scale-out.md), then the merge by hand: the unsharded bytes.
r=$(OUT=basin SHARDS=4 TFSIM=$tfsim sbatch --parsable --array=3 "$sbatch_script" "${basin[@]}") || bad "rerun submit"
wait_jobs "${r%%;*}" || exit 1
OUT=basin SHARDS=4 TFSIM=$tfsim bash "$sbatch_script" merge >merge.log 2>&1 || bad "merge by hand: $(tail -2 merge.log)"
n=$($py "$src/tests/same_tree.py" basin.ref basin) && ok "task 3 rerun alone, merged by hand: the unsharded bytes ($n files)" \
  || bad "rerun and merge by hand != unsharded: $n"

[ $fails -eq 0 ] && echo "all slurm tests passed" || { echo "$fails slurm test(s) failed"; exit 1; }
