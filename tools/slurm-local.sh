#!/usr/bin/env bash
# A one-node Slurm under a temporary directory, without systemd (as root; Debian 12's slurmctld,
# slurmd, slurm-client, munge), following shared/reference/slurm-one-node.md: munged with its own
# key and socket, slurm.conf with linuxproc/none/cons_tres, no accounting, jobcomp/filetxt,
# NodeAddr=127.0.0.1 and the node line of `slurmd -C`.
# Usage: tools/slurm-local.sh start DIR    (prints `export SLURM_CONF=...`; exit 77: cannot start)
#        tools/slurm-local.sh stop [DIR]   (stops the daemons by their pid files; without DIR the
#                                           instance the state folder records)
#        tools/slurm-local.sh run -- COMMAND...   (start in a temporary DIR, run, stop; exit 77
#                                                   when Slurm cannot start here)
# The daemons listen on fixed ports, so one instance runs per node. Every instance records its
# folder, its daemons' pids and (for `run`) its own pid in a fixed per-user state folder
# ($SFTC_SLURM_LOCAL_STATE, default /tmp/sftc-slurm-local-UID); `start` first stops the daemons of
# an earlier instance whose owner is gone (a SIGKILLed `run` leaves them running), and refuses
# (exit 75) while that owner still runs. An instance made by `start DIR` has no owner: the next
# start replaces it.
set -euo pipefail
skip() { echo "slurm-local: cannot start Slurm here: $*" >&2; exit 77; }
S=${SFTC_SLURM_LOCAL_STATE:-/tmp/sftc-slurm-local-$(id -u)}

# alive NAME PID: PID is a running NAME (not a recycled pid of another program).
alive() { [ -n "$2" ] && [ "$(cat "/proc/$2/comm" 2>/dev/null)" = "$1" ]; }

# stop_pids FILE: TERM each "NAME PID" line's process that is still NAME, wait up to 10 s, then KILL.
stop_pids() {
  local f=$1 name pid i left
  [ -f "$f" ] || return 0
  while read -r name pid; do alive "$name" "$pid" && kill "$pid" 2>/dev/null || true; done <"$f"
  for i in $(seq 1 50); do
    left=0
    while read -r name pid; do alive "$name" "$pid" && left=1; done <"$f"
    [ "$left" -eq 0 ] && return 0
    sleep 0.2
  done
  while read -r name pid; do alive "$name" "$pid" && kill -9 "$pid" 2>/dev/null || true; done <"$f"
}

# The daemons of instance folder R as "NAME PID" lines.
instance_pids() {
  local R=$1 name f
  for name in slurmd slurmctld munged; do
    case $name in munged) f=$R/munge/munged.pid ;; *) f=$R/run/$name.pid ;; esac
    [ -f "$f" ] && echo "$name $(cat "$f")"
  done
  return 0
}

# Stop what an earlier instance left behind, unless its owner still runs.
stop_previous() {
  mkdir -p "$S"
  local owner
  owner=$(cat "$S/owner" 2>/dev/null || true)
  # (The owner is a shell running this script; a recycled pid runs something else.)
  if [ -n "$owner" ] && [ "$owner" != "$$" ] &&
    { tr '\0' ' ' <"/proc/$owner/cmdline"; } 2>/dev/null | grep -q slurm-local; then
    echo "slurm-local: another instance (pid $owner, $(cat "$S/instance" 2>/dev/null)) is running" >&2
    exit 75
  fi
  if [ -f "$S/pids" ]; then
    echo "slurm-local: stopping the daemons of an earlier instance ($(cat "$S/instance" 2>/dev/null))" >&2
    stop_pids "$S/pids"
  fi
  rm -f "$S/pids" "$S/instance" "$S/owner"
}

start() {
  local R=$1
  [ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs as root)"
  for b in munged munge unmunge slurmctld slurmd sinfo sbatch srun; do
    command -v "$b" >/dev/null || skip "$b not installed (tools/ensure-deps.sh installs slurmctld slurmd slurm-client munge)"
  done
  id munge >/dev/null 2>&1 || skip "no munge user"
  stop_previous
  [ -z "${SLURM_LOCAL_OWNER:-}" ] || echo "$SLURM_LOCAL_OWNER" >"$S/owner"
  echo "$R" >"$S/instance"
  mkdir -p "$R"/{etc,state,spool,log,run,munge}
  chmod 755 "$R" "$R/munge"; chown munge:munge "$R/munge"
  dd if=/dev/urandom of="$R/munge/munge.key" bs=1 count=1024 status=none
  chown munge:munge "$R/munge/munge.key"; chmod 400 "$R/munge/munge.key"
  su -s /bin/sh munge -c "munged --key-file=$R/munge/munge.key --socket=$R/munge/munge.socket.2 \
    --pid-file=$R/munge/munged.pid --log-file=$R/munge/munged.log --seed-file=$R/munge/munged.seed" \
    || skip "munged did not start"
  instance_pids "$R" >"$S/pids"
  munge -S "$R/munge/munge.socket.2" -n | unmunge -S "$R/munge/munge.socket.2" >/dev/null \
    || skip "munge round trip failed"
  local host node
  host=$(hostname -s)
  node=$(slurmd -C | head -1)
  cat > "$R/etc/slurm.conf" <<CONF
ClusterName=ci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$R/munge/munge.socket.2
StateSaveLocation=$R/state
SlurmdSpoolDir=$R/spool
SlurmctldPidFile=$R/run/slurmctld.pid
SlurmdPidFile=$R/run/slurmd.pid
SlurmctldLogFile=$R/log/slurmctld.log
SlurmdLogFile=$R/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
MpiDefault=none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$R/log/jobcomp.txt
ReturnToService=2
MailProg=/bin/true
MinJobAge=300
MaxArraySize=100001
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$R/etc/slurm.conf
  slurmctld -c || { stop "$R"; skip "slurmctld did not start (see $R/log/slurmctld.log)"; }
  slurmd || { stop "$R"; skip "slurmd did not start (see $R/log/slurmd.log)"; }
  local i
  # (The daemons write their pid files once they have forked.)
  for i in $(seq 1 50); do
    [ -s "$R/run/slurmctld.pid" ] && [ -s "$R/run/slurmd.pid" ] && break
    sleep 0.1
  done
  instance_pids "$R" >"$S/pids"
  for i in $(seq 1 60); do
    # Recorded again once the node is idle: on a loaded machine a pid file can come after the 5 s.
    sinfo -h -o %T 2>/dev/null | grep -qx idle && {
      instance_pids "$R" >"$S/pids"; echo "export SLURM_CONF=$SLURM_CONF"; return 0; }
    sleep 0.5
  done
  stop "$R"; skip "the node did not become idle in 30 s (see $R/log)"
}

stop() {
  local R=${1:-} recorded
  recorded=$(cat "$S/instance" 2>/dev/null || true)
  [ -n "$R" ] || R=$recorded
  [ -n "$R" ] || { echo "slurm-local: no instance recorded in $S" >&2; return 0; }
  local t
  t=$(mktemp)
  instance_pids "$R" >"$t"
  stop_pids "$t"
  rm -f "$t"
  if [ "$R" = "$recorded" ]; then
    [ -f "$S/pids" ] && stop_pids "$S/pids"
    rm -f "$S/pids" "$S/instance" "$S/owner"
  fi
}

case "${1:-}" in
  start) start "$2" ;;
  stop) stop "${2:-}" ;;
  run)
    shift; [ "${1:-}" = "--" ] && shift
    R=$(mktemp -d /tmp/slurm-local.XXXXXX)
    trap 'stop "$R"' EXIT
    SLURM_LOCAL_OWNER=$$ start "$R" >/dev/null
    export SLURM_CONF=$R/etc/slurm.conf
    "$@" ;;
  *) echo "usage: $0 start DIR | stop [DIR] | run -- COMMAND..." >&2; exit 2 ;;
esac
