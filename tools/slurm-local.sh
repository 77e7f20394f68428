#!/usr/bin/env bash
# A one-node Slurm under a temporary directory, without systemd (as root; Debian 12's slurmctld,
# slurmd, slurm-client, munge), following shared/reference/slurm-one-node.md: munged with its own
# key and socket, slurm.conf with linuxproc/none/cons_tres, no accounting, jobcomp/filetxt,
# NodeAddr=127.0.0.1 and the node line of `slurmd -C`.
# Usage: tools/slurm-local.sh start DIR    (prints `export SLURM_CONF=...`; exit 77: cannot start)
#        tools/slurm-local.sh stop DIR     (stops the daemons by their pid files)
#        tools/slurm-local.sh run -- COMMAND...   (start in a temporary DIR, run, stop; exit 77
#                                                   when Slurm cannot start here)
set -euo pipefail
skip() { echo "slurm-local: cannot start Slurm here: $*" >&2; exit 77; }

start() {
  local R=$1
  [ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs as root)"
  for b in munged munge unmunge slurmctld slurmd sinfo sbatch srun; do
    command -v "$b" >/dev/null || skip "$b not installed (tools/ensure-deps.sh installs slurmctld slurmd slurm-client munge)"
  done
  id munge >/dev/null 2>&1 || skip "no munge user"
  mkdir -p "$R"/{etc,state,spool,log,run,munge}
  chmod 755 "$R" "$R/munge"; chown munge:munge "$R/munge"
  dd if=/dev/urandom of="$R/munge/munge.key" bs=1 count=1024 status=none
  chown munge:munge "$R/munge/munge.key"; chmod 400 "$R/munge/munge.key"
  su -s /bin/sh munge -c "munged --key-file=$R/munge/munge.key --socket=$R/munge/munge.socket.2 \
    --pid-file=$R/munge/munged.pid --log-file=$R/munge/munged.log --seed-file=$R/munge/munged.seed" \
    || skip "munged did not start"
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
  slurmctld -c || skip "slurmctld did not start (see $R/log/slurmctld.log)"
  slurmd || skip "slurmd did not start (see $R/log/slurmd.log)"
  local i
  for i in $(seq 1 60); do
    sinfo -h -o %T 2>/dev/null | grep -qx idle && { echo "export SLURM_CONF=$SLURM_CONF"; return 0; }
    sleep 0.5
  done
  stop "$R"; skip "the node did not become idle in 30 s (see $R/log)"
}

stop() {
  local R=$1 f
  for f in "$R/run/slurmd.pid" "$R/run/slurmctld.pid" "$R/munge/munged.pid"; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
}

case "${1:-}" in
  start) start "$2" ;;
  stop) stop "$2" ;;
  run)
    shift; [ "${1:-}" = "--" ] && shift
    R=$(mktemp -d /tmp/slurm-local.XXXXXX)
    trap 'stop "$R"' EXIT
    start "$R" >/dev/null
    export SLURM_CONF=$R/etc/slurm.conf
    "$@" ;;
  *) echo "usage: $0 start DIR | stop DIR | run -- COMMAND..." >&2; exit 2 ;;
esac
