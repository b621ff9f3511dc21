# A one-node Slurm cluster of this machine, in a directory of its own, for
# the tests and benchmarks of the Slurm job array (docs/scale-out.md).
# Source it (bash), then
#
#   slurm_local_start      # writes the configuration, starts munged, slurmctld, slurmd
#   sbatch ... / squeue ... # SLURM_CONF points at the cluster
#   slurm_local_stop       # cancels its jobs, stops the three daemons by their ids
#
# slurm_local_start writes into $SLURM_LOCAL (a new mktemp -d under /tmp:
# munged wants execute permission for all on every directory above its
# socket): etc/slurm.conf, munge/munge.key (1024 random bytes, mode 0400),
# and the state, spool, log and pid files. The daemons run as the current
# user (root or not: SlurmUser and SlurmdUser are that user, who can then
# run jobs as itself only), in the foreground as children of this shell,
# on two free TCP ports of 127.0.0.1. No cgroups (proctrack/linuxproc,
# task/none) and no accounting database (squeue --states=all and scontrol
# show job tell the jobs' states and exit codes; they are kept 10 minutes).
# The callers trap EXIT INT TERM to slurm_local_stop.

SLURM_LOCAL=""
SLURM_LOCAL_PIDS=()
# The daemons are in /usr/sbin, which is not on a user's PATH on Debian.
case ":$PATH:" in *:/usr/sbin:*) ;; *) PATH=$PATH:/usr/sbin:/sbin ;; esac

slurm_local_log() { echo "slurm_local: $*" >&2; }

# slurm_local_wait SECONDS CMD...: until CMD succeeds (every 0.2 s); 1 on timeout.
slurm_local_wait() {
  local end=$(( $(date +%s) + $1 )); shift
  until "$@" >/dev/null 2>&1; do
    [ "$(date +%s)" -ge "$end" ] && return 1
    sleep 0.2
  done
}

# slurm_local_gone PID: the process has ended (a zombie until waited for counts as ended).
slurm_local_gone() { ! kill -0 "$1" 2>/dev/null || [ "$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -c1)" = Z ]; }
slurm_local_munge_ok() { munge -n -S "$SLURM_LOCAL/run/munge.sock" | unmunge -S "$SLURM_LOCAL/run/munge.sock"; }
slurm_local_node_idle() { [ "$(sinfo -h -n "$(hostname -s)" -o %T)" = idle ]; }

# slurm_local_conf NODE_LINE CTLD_PORT SLURMD_PORT: the slurm.conf of the cluster.
slurm_local_conf() {
  local d=$SLURM_LOCAL user; user=$(id -un)
  cat <<EOF
# One node, this machine, written by scripts/slurm_local.sh.
ClusterName=tfgen
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$2
SlurmdPort=$3
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/run/munge.sock
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=600
KillWait=5
$1 NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=tfgen Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

# Two free TCP ports of 127.0.0.1 (bound at once, so they differ).
slurm_local_ports() {
  /usr/bin/python3 -c "
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(('127.0.0.1', 0))
print(*(x.getsockname()[1] for x in s))"
}

slurm_local_start() {
  local c
  for c in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
    command -v "$c" >/dev/null || { slurm_local_log "error: $c not found (Slurm and munge: scripts/setup.sh --tests)"; return 1; }
  done
  SLURM_LOCAL=$(mktemp -d /tmp/tfgen-slurm.XXXXXX) || return 1
  local d=$SLURM_LOCAL
  mkdir -p "$d/etc" "$d/munge" "$d/run" "$d/state" "$d/spool" "$d/log"
  # munged refuses group- or world-writable directories on its paths: the
  # modes explicit, whatever the umask.
  chmod 755 "$d" "$d/etc" "$d/run" "$d/state" "$d/spool" "$d/log"; chmod 700 "$d/munge"
  head -c 1024 /dev/urandom >"$d/munge/munge.key"; chmod 400 "$d/munge/munge.key"
  munged -F --socket="$d/run/munge.sock" --key-file="$d/munge/munge.key" --pid-file="$d/run/munged.pid" \
    --seed-file="$d/munge/munged.seed" --log-file="$d/log/munged.log" 2>>"$d/log/munged.log" &
  SLURM_LOCAL_PIDS+=($!)
  slurm_local_wait 10 slurm_local_munge_ok || { slurm_local_log "error: munged did not start"; slurm_local_logs; return 1; }

  # The node as slurmd sees it (CPUs, sockets, cores, threads, RealMemory).
  local node host; node=$(slurmd -C | head -1); host=$(hostname -s)
  [ "${node%% *}" = "NodeName=$host" ] || { slurm_local_log "error: slurmd -C names '${node%% *}', hostname -s '$host'"; return 1; }
  local ports; ports=$(slurm_local_ports) || return 1
  # shellcheck disable=SC2086
  slurm_local_conf "$node" $ports >"$d/etc/slurm.conf"
  export SLURM_CONF=$d/etc/slurm.conf
  slurmctld -D -f "$SLURM_CONF" >>"$d/log/slurmctld.out" 2>&1 &
  SLURM_LOCAL_PIDS+=($!)
  slurm_local_wait 20 scontrol ping || { slurm_local_log "error: slurmctld does not answer"; slurm_local_logs; return 1; }
  slurmd -D -f "$SLURM_CONF" >>"$d/log/slurmd.out" 2>&1 &
  SLURM_LOCAL_PIDS+=($!)
  slurm_local_wait 30 slurm_local_node_idle || { slurm_local_log "error: node $host not idle"; slurm_local_logs; return 1; }
}

# Every log of the cluster, to stderr (for a failure).
slurm_local_logs() {
  local f
  for f in "$SLURM_LOCAL"/log/*; do
    [ -s "$f" ] || continue
    echo "--- $f (last 40 lines)" >&2; tail -40 "$f" >&2
  done
  command -v sinfo >/dev/null && [ -n "${SLURM_CONF:-}" ] && { sinfo -R >&2; squeue --states=all >&2; } 2>/dev/null
}

# Cancels the cluster's jobs (at most 15 s for them to end), stops the
# daemons it started by their process ids (TERM, then KILL after 10 s) and
# removes $SLURM_LOCAL. Safe to call twice.
slurm_local_stop() {
  [ -n "$SLURM_LOCAL" ] || return 0
  # Only this cluster's jobs: SLURM_CONF must be its configuration (never
  # the machine's own cluster), and its slurmctld must be running.
  if [ ${#SLURM_LOCAL_PIDS[@]} -ge 2 ] && [ "${SLURM_CONF:-}" = "$SLURM_LOCAL/etc/slurm.conf" ] \
     && scontrol ping >/dev/null 2>&1; then
    scancel --user="$(id -un)" 2>/dev/null
    slurm_local_wait 15 test -z "$(squeue -h 2>/dev/null)"
  fi
  local i p
  for ((i = ${#SLURM_LOCAL_PIDS[@]} - 1; i >= 0; i--)); do  # slurmd, slurmctld, munged
    p=${SLURM_LOCAL_PIDS[i]}
    kill -TERM "$p" 2>/dev/null || continue
    slurm_local_wait 10 slurm_local_gone "$p" || kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  SLURM_LOCAL_PIDS=()
  rm -rf "$SLURM_LOCAL"; SLURM_LOCAL=""
}
