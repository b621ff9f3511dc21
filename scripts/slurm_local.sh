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
# The callers trap EXIT INT TERM to slurm_local_stop. Safe under set -eu.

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
slurm_local_ctld_up() { [[ "$(scontrol ping 2>/dev/null)" == *'is UP'* ]]; }  # its exit status is 0 either way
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
  export SLURM_CONF=$d/etc/slurm.conf
  # A port can be taken between its choice and the bind: then the daemon
  # ends at once, and both start again on two other ports.
  local attempt rc
  for attempt in 1 2 3; do
    rc=0; slurm_local_daemons "$node" || rc=$?
    [ $rc -eq 0 ] && return 0
    [ $rc -eq 2 ] && [ $attempt -lt 3 ] || break
    slurm_local_log "a daemon ended at its start (attempt $attempt): again on other ports"
    slurm_local_kill 1; rm -rf "${d:?}/state/"*
  done
  slurm_local_log "error: slurmctld and slurmd did not come up on node $host (attempt $attempt of 3)"
  slurm_local_logs
  return 1
}

# slurm_local_daemons NODE_LINE: writes slurm.conf on two free ports, starts
# slurmctld (until scontrol ping answers), then slurmd (until the node is
# idle); 2 if one of them ended first, 1 on a timeout.
slurm_local_daemons() {
  local ports pid
  ports=$(slurm_local_ports) || return 1
  # shellcheck disable=SC2086
  slurm_local_conf "$1" $ports >"$SLURM_CONF"
  slurmctld -D -f "$SLURM_CONF" >>"$SLURM_LOCAL/log/slurmctld.out" 2>&1 &
  pid=$!; SLURM_LOCAL_PIDS+=("$pid")
  slurm_local_until 20 "$pid" slurm_local_ctld_up || return $?
  slurmd -D -f "$SLURM_CONF" >>"$SLURM_LOCAL/log/slurmd.out" 2>&1 &
  pid=$!; SLURM_LOCAL_PIDS+=("$pid")
  slurm_local_until 30 "$pid" slurm_local_node_idle
}

# slurm_local_until SECONDS PID CMD...: 0 once CMD succeeds, 2 if process
# PID ended first, 1 after SECONDS.
slurm_local_until() {
  local end=$(( $(date +%s) + $1 )) pid=$2; shift 2
  until "$@" >/dev/null 2>&1; do
    slurm_local_gone "$pid" && return 2
    [ "$(date +%s)" -ge "$end" ] && return 1
    sleep 0.2
  done
}

# slurm_local_kill FROM: stops the daemons started from index FROM of
# SLURM_LOCAL_PIDS on (0 munged, then slurmctld, slurmd), last first, by
# their ids: TERM, then KILL after 10 s.
slurm_local_kill() {
  local i p
  for ((i = ${#SLURM_LOCAL_PIDS[@]} - 1; i >= $1; i--)); do
    p=${SLURM_LOCAL_PIDS[i]}
    if kill -TERM "$p" 2>/dev/null; then
      slurm_local_wait 10 slurm_local_gone "$p" || kill -KILL "$p" 2>/dev/null
    fi
    wait "$p" 2>/dev/null || true
  done
  SLURM_LOCAL_PIDS=("${SLURM_LOCAL_PIDS[@]:0:$1}")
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
     && slurm_local_ctld_up 2>/dev/null; then
    scancel --user="$(id -un)" 2>/dev/null || true
    slurm_local_wait 15 test -z "$(squeue -h 2>/dev/null)" || true
  fi
  slurm_local_kill 0
  rm -rf "$SLURM_LOCAL"; SLURM_LOCAL=""
}
